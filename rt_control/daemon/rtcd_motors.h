/* rt_control daemon: the motor backend.
 *
 * LCM (default): joint commands go out in <prefix>CMD and joint q/qd/tau come in with
 * <prefix>STATE (the simulator, sim_bridge).
 * CAN: the same controller output goes to MIT-mode motors through rtc_can (one
 * SocketCAN socket per interface), and joint q/qd/tau come from the motors' replies.
 * IMU and ankle F/T still come from <prefix>STATE: on the robot they are separate
 * sensors, in simulation sim_bridge publishes them. No CMD is published in CAN mode.
 *
 * Motor table: joint i (docs/CONVENTIONS.md order) is motor id i + 1, actuator type
 * "cosmos", spread over the interfaces in order, as evenly as possible (10 motors on
 * 4 buses: 3, 3, 2, 2). The driver's bus-load check refuses more than 3 per 1 Mbit/s
 * bus at 1 kHz. Any latched CAN fault sends the driver's safe state (rtc_can): every
 * motor that still answers is damped (kp 0, kd = the controller's kd_damp, tau_ff 0),
 * every lost one (no reply, driver error, its bus lost) is commanded off (FD); the
 * daemon's output mirrors that. Allocation-free after rtcd_motors_init. */
#ifndef RTCD_MOTORS_H
#define RTCD_MOTORS_H
#include <stdint.h>

#include "cosmos_motor_status_t.h"
#include "rtc/rtc.h"
#include "rtc_can.h"

enum { RTCD_MOTORS_LCM = 0, RTCD_MOTORS_CAN = 1 };
#define RTCD_CAN_BITRATE 1000000 /* bit/s of every bus */

typedef struct {
  int backend;               /* RTCD_MOTORS_* */
  rtc_can drv;               /* CAN only */
  rtc_can_meas meas[RTC_NJ]; /* after the last write */
  uint32_t faults;           /* driver faults latched at the last write (RTC_CAN_FAULT_*) */
  int64_t zero_ticks;        /* ticks sent as the safe state (fault) or zero torque (not ready) */
  int wait_ms;               /* read: wait up to this long for outstanding replies */
} rtcd_motors;

/* Parses "--motors" ("lcm" or "can"). Returns RTCD_MOTORS_* or -1. */
int rtcd_motors_parse_backend(const char *s);
/* Builds the motor table from a comma-separated interface list ("vcan0,vcan1,...").
 * Returns 0, or -1 with one sentence in err (empty or too long name, too many
 * interfaces). The bus load is checked by rtcd_motors_init. */
int rtcd_motors_table(const char *if_list, double rate_hz, rtc_can_cfg *cfg, char *err, int errlen);
/* LCM: nothing to open. CAN: checks cfg (bus load), opens the sockets through ops
 * (ctx passed to them) and queues the enable sequence. Returns 0 or -1 (err). */
int rtcd_motors_init(rtcd_motors *m, int backend, const rtc_can_cfg *cfg, const rtc_can_ops *ops,
                     void *ctx, int wait_ms, char *err, int errlen);
/* CAN: 1 once every motor has replied at least once (its q is known). LCM: 1. */
int rtcd_motors_ready(const rtcd_motors *m);
/* CAN: drains the replies (waiting up to wait_ms for outstanding ones) and writes
 * each motor's latest q (rad), qd (rad/s), tau (N·m) into s. LCM: nothing. */
void rtcd_motors_read(rtcd_motors *m, rtc_sensors *s);
/* CAN: sends out (or zero torque if !ready) to every motor; on a latched fault out
 * mirrors what the motors got: damped ones tau_ff 0, kp 0, kd damp_kd, qd_des 0; lost
 * ones (commanded off) all 0. Not ready and no fault: all 0. Returns the latched driver
 * faults. LCM: 0. */
uint32_t rtcd_motors_write(rtcd_motors *m, rtc_output *out, int ready);
/* Fills a MOTOR_STATUS message. fault[i] = motor i's RTC_CAN_MFAULT_* bits | the
 * driver's RTC_CAN_FAULT_* bits << 8. */
void rtcd_motors_status(const rtcd_motors *m, int64_t utime, cosmos_motor_status_t *st);
/* CAN: sends the disable sequence (FD), then closes the sockets. */
void rtcd_motors_close(rtcd_motors *m);
#endif
