/* Validation of every message rt_control reads (STATE, REQUEST, GROUND_TRUTH), before it
 * can change what the robot does. Pure functions over the raw datagram and the last
 * accepted message: no I/O, no allocation (the fuzz targets call them directly).
 *
 * A STATE is accepted only if it decodes at its fixed size with the right fingerprint,
 * every field is finite, every value is physically possible (bounds below), its seq and
 * utime move forward together by a plausible amount, and the attitude moved no more than
 * the gyro allows over the elapsed time. A repeat of the last seq is a lockstep resend
 * only if it is byte-identical. Anything else is dropped and counted by its verdict. */
#ifndef RTCD_CHECK_H
#define RTCD_CHECK_H
#include <stdint.h>

#include "cosmos_control_request_t.h"
#include "cosmos_robot_state_t.h"
#include "cosmos_sim_ground_truth_t.h"

enum {
  RTCD_RX_OK = 0,
  RTCD_RX_DECODE,      /* wrong size, fingerprint or truncated */
  RTCD_RX_NONFINITE,   /* a NaN or Inf field */
  RTCD_RX_IMPLAUSIBLE, /* beyond a physical bound, or attitude jump beyond the gyro */
  RTCD_RX_OLD,         /* seq or utime going backwards (replay, out of order) */
  RTCD_RX_JUMP,        /* seq or utime jumping further forward than a real stream does */
  RTCD_RX_REPEAT,      /* the last seq again, same bytes (a lockstep resend: not an error) */
  RTCD_RX_CONFLICT,    /* the last seq again with different bytes (forged or corrupted) */
  RTCD_RX_RESET,       /* REQUEST MODE_RESET: never accepted over LCM */
  RTCD_RX_KINDS
};
extern const char *const rtcd_rx_names[RTCD_RX_KINDS];

/* Physical bounds of a STATE sample (robot_state_t units). */
#define RTCD_MAX_Q 10.0         /* rad: no joint turns more than this */
#define RTCD_MAX_QD 100.0       /* rad/s */
#define RTCD_MAX_TAU 1000.0     /* N m */
#define RTCD_MAX_GYRO 35.0      /* rad/s per axis (a 2000 deg/s IMU saturates here) */
#define RTCD_MAX_ACCEL 160.0    /* m/s^2 per axis (16 g) */
#define RTCD_MAX_FORCE 10000.0  /* N, ankle F/T */
#define RTCD_MAX_TORQUE 1000.0  /* N m, ankle F/T */
#define RTCD_QUAT_NORM_TOL 0.05 /* | |q| - 1 | */
#define RTCD_ATT_MARGIN 0.01    /* rad allowed beyond gyro * dt * 1.5 */
#define RTCD_MAX_SEQ_JUMP 100   /* periods a real stream may skip (0.1 s at 1 kHz) */
/* REQUEST targets (the scenario and --v-target bounds). */
#define RTCD_MAX_V_TARGET 2.0 /* m/s */
#define RTCD_MAX_Y_TARGET 1.0 /* m */

#define RTCD_STATE_RAW_MAX 1024
typedef struct {
  int have;
  int64_t period_us; /* control period of the stream, us */
  int64_t seq, utime;
  double quat[4], gyro[3];
  int raw_n;
  unsigned char raw[RTCD_STATE_RAW_MAX];
} rtcd_state_ref;

void rtcd_state_ref_init(rtcd_state_ref *r, int64_t period_us);
/* Decodes and checks one STATE datagram against r (the last accepted). Returns RTCD_RX_*;
 * *out is decoded for every verdict but DECODE. */
int rtcd_check_state(const rtcd_state_ref *r, const void *data, int size, cosmos_robot_state_t *out);
/* Makes *m (raw data[0..size)) the last accepted STATE. */
void rtcd_state_ref_accept(rtcd_state_ref *r, const cosmos_robot_state_t *m, const void *data, int size);
/* REQUEST: DECODE, RESET (dropped), NONFINITE, IMPLAUSIBLE (unknown mode, target out of
 * range), OLD (utime before last_utime), else OK. An ESTOP that decodes is always OK
 * (fail-safe direction), with its targets zeroed. */
int rtcd_check_request(int64_t last_utime, const void *data, int size, cosmos_control_request_t *out);
/* GROUND_TRUTH: DECODE, NONFINITE (velocity), OLD (seq backwards), else OK. */
int rtcd_check_gt(int64_t last_seq, const void *data, int size, cosmos_sim_ground_truth_t *out);
#endif
