/* The motor logic of mit_motor_emu (one emulated MIT-mode driver board), apart from
 * the sockets so that host tests can run it: FC/FD/FE and commands, the MIT law into
 * a first-order motor, and the firmware's command watchdog.
 *
 * Watchdog: a board in motor mode that receives no frame for watchdog_s seconds
 * leaves motor mode by itself (as after FD: no torque) and counts it; it answers
 * as before, with torque 0, and stays out of motor mode until the next FC. */
#ifndef MIT_EMU_MODEL_H
#define MIT_EMU_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "mitcan.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MIT_EMU_DEFAULT_WATCHDOG_S 0.025 /* no frame for 25 ms: leave motor mode */

typedef struct {
  const mitcan_range *r;
  double inertia, damping; /* kg·m², N·m·s/rad */
  double watchdog_s;       /* <= 0: no watchdog */
} mit_emu_params;

typedef struct {
  int enabled;        /* in motor mode */
  mitcan_cmd cmd;     /* latest command */
  double q, qd, tau;  /* rad, rad/s, N·m (tau: what the last model step applied) */
  double last_t;      /* s, time of the last model step */
  double last_rx_t;   /* s, time of the last frame received */
  long watchdog_trips;
} mit_emu_motor;

/* Starts a motor at time t: disabled, at rest at q = 0. */
void mit_emu_motor_init(mit_emu_motor *m, double t);
/* The watchdog at time t: returns 1 if it trips now (the motor leaves motor mode). */
int mit_emu_watchdog(const mit_emu_params *p, mit_emu_motor *m, double t);
/* One received 8-byte frame at time t: watchdog check, model step to t (dt capped
 * at 10 ms), then FC/FD/FE or the command. Frames of another length are ignored
 * (returns 0); else returns 1 (the firmware answers it). */
int mit_emu_frame(const mit_emu_params *p, mit_emu_motor *m, const uint8_t *data, size_t len,
                  double t);
/* The reply a board sends now (motor id, p, v, torque; 48 V, 30 °C). Returns its length. */
int mit_emu_reply(const mit_emu_params *p, const mit_emu_motor *m, int id, int reply_len,
                  uint8_t out[8]);

#ifdef __cplusplus
}
#endif
#endif
