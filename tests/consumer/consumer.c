/* Uses the installed libraries the way an outside project would: steps rtc_core on a
 * made-up standing sensor packet and checks the output is finite and the mode is STAND;
 * also touches the gait library, the CAN codec and an LCM type so each links.
 * Exit 0 ok, 1 a check failed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cosmos_robot_state_t.h"
#include "mitcan.h"
#include "rtc/rtc.h"
#include "rtc_gaitlib.h"

int main(void) {
  static rtc_controller c;
  rtc_params p;
  rtc_params_default(&p);
  if (rtc_init(&c, rtc_robot(), rtc_gaitlib_default(), &p) != 0) {
    fprintf(stderr, "consumer: rtc_init failed\n");
    return 1;
  }
  rtc_sensors s;
  memset(&s, 0, sizeof s);
  const rtc_robot_params *rp = rtc_robot();
  for (int l = 0; l < 2; ++l)
    for (int k = 0; k < 3; ++k) s.q[5 * l + 2 + k] = rp->stand_sagittal[k];
  s.imu_quat[0] = 1;
  s.imu_accel[2] = 9.81;
  s.ankle_force[0][2] = s.ankle_force[1][2] = -130;
  rtc_request req = {RTC_MODE_STAND, 0.0, 0.0};
  rtc_output o;
  int64_t now = 1000000;
  for (int i = 0; i < 200; ++i) {
    now += 1000;
    s.t_us = now;
    rtc_step(&c, &req, &s, now, &o);
  }
  int bad = 0;
  for (int j = 0; j < RTC_NJ; ++j)
    if (!isfinite(o.tau_ff[j]) || !isfinite(o.q_des[j]) || !isfinite(o.kp[j]) ||
        !isfinite(o.kd[j]))
      bad = 1;
  if (bad || o.mode != RTC_MODE_STAND || o.faults != 0) {
    fprintf(stderr, "consumer: after 200 ticks mode %d faults 0x%x finite %d (want mode %d)\n",
            o.mode, (unsigned)o.faults, !bad, RTC_MODE_STAND);
    return 1;
  }
  uint8_t frame[MITCAN_CMD_LEN];
  mitcan_pack_zero_torque(mitcan_range_get(MITCAN_COSMOS), frame);
  cosmos_robot_state_t msg;
  memset(&msg, 0, sizeof msg);
  printf("consumer: rtc_core STAND ok after 200 ticks (knee tau_ff %.2f N m), %d gaits, "
         "robot_state_t %d bytes\n", o.tau_ff[3], rtc_gaitlib_count(),
         cosmos_robot_state_t_encoded_size(&msg));
  return 0;
}
