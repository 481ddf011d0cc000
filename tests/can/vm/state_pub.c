/* can_vm_state_pub: publishes a standing robot's STATE (upright IMU, half the
 * weight on each ankle F/T, zero joints) at a fixed rate, for VM case 6: the
 * rt_control daemon in real time with CAN motors needs a STATE to run its loop
 * (IMU and F/T come over LCM; the joints come from the CAN motors).
 *
 * usage: can_vm_state_pub --lcm-url URL --prefix P [--rate HZ] [--seconds S]
 * Exits 0 after S seconds; 2 on bad arguments or if LCM cannot start. */
#define _GNU_SOURCE
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cosmos_robot_state_t.h"

#define WEIGHT_N (30.0 * 9.81) /* about the model's mass; only its sign matters here */

static int64_t now_us(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000 + t.tv_nsec / 1000;
}

int main(int argc, char **argv) {
  const char *url = NULL, *prefix = NULL;
  double rate = 200.0, seconds = 5.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--lcm-url")) url = argv[i + 1];
    else if (!strcmp(argv[i], "--prefix")) prefix = argv[i + 1];
    else if (!strcmp(argv[i], "--rate")) rate = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--seconds")) seconds = atof(argv[i + 1]);
    else { fprintf(stderr, "can_vm_state_pub: bad option '%s'\n", argv[i]); return 2; }
  }
  if (!url || !prefix || argc % 2 == 0 || !(rate > 0) || !(seconds > 0)) {
    fprintf(stderr, "usage: can_vm_state_pub --lcm-url URL --prefix P [--rate HZ] [--seconds S]\n");
    return 2;
  }
  lcm_t *lcm = lcm_create(url);
  if (!lcm) { fprintf(stderr, "can_vm_state_pub: lcm_create(%s) failed\n", url); return 2; }
  char ch[128];
  snprintf(ch, sizeof ch, "%sSTATE", prefix);
  cosmos_robot_state_t m;
  memset(&m, 0, sizeof m);
  m.imu_quat[0] = 1.0;
  m.imu_accel[2] = 9.81;
  m.ankle_force[0][2] = m.ankle_force[1][2] = WEIGHT_N / 2;
  const int64_t t0 = now_us(), period = (int64_t)(1e6 / rate);
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  long n = 0;
  for (; now_us() - t0 < (int64_t)(seconds * 1e6); ++n) {
    /* STATE's seq counts 1 ms control periods (robot_state_t.lcm), so at 20 Hz it advances
     * by the periods elapsed: the daemon rejects a seq that lags its utime as a jump. */
    m.utime = now_us();
    m.seq = (m.utime - t0) / 1000;
    m.sim_time = (double)(m.utime - t0) * 1e-6;
    cosmos_robot_state_t_publish(lcm, ch, &m);
    next.tv_nsec += (long)(period * 1000);
    while (next.tv_nsec >= 1000000000L) { next.tv_nsec -= 1000000000L; ++next.tv_sec; }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
  }
  printf("can_vm_state_pub: %ld STATE messages on %s\n", n, ch);
  lcm_destroy(lcm);
  return 0;
}
