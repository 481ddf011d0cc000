/* mitcan: the "MIT mode" actuator CAN protocol of the mini-cheetah motor
 * firmware (B. Katz), as used by T-Motor/CubeMars AK-series drivers.
 *
 * Pure C11, no allocation, no I/O: packs command frames, parses reply frames,
 * builds the three special frames, and holds range tables per actuator type.
 * All physical quantities are SI at the actuator output: rad, rad/s, N·m,
 * N·m/rad, N·m·s/rad. Frames are the 8 data bytes only; the CAN id is the
 * caller's business (command frames go to can id = motor id). */
#ifndef MITCAN_H
#define MITCAN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MITCAN_CMD_LEN 8         /* command and special frames: 8 data bytes */
#define MITCAN_REPLY_MIN_LEN 6   /* id, pos 16, vel 12, current 12 */
#define MITCAN_REPLY_MAX_LEN 8   /* + temperature, error code */

/* Bit widths of the packed fields. */
#define MITCAN_P_BITS 16
#define MITCAN_V_BITS 12
#define MITCAN_KP_BITS 12
#define MITCAN_KD_BITS 12
#define MITCAN_T_BITS 12

/* Range table of one actuator type. The same P, V, T ranges scale the reply;
 * the reply's 12-bit "current" field is torque (i_q * kt * gear), scaled by
 * [t_min, t_max], as in the reference firmware. */
typedef struct {
  const char *name;     /* e.g. "ak80-9-v2" */
  double p_min, p_max;  /* position, rad */
  double v_min, v_max;  /* velocity, rad/s */
  double kp_min, kp_max;/* stiffness, N·m/rad */
  double kd_min, kd_max;/* damping, N·m·s/rad */
  double t_min, t_max;  /* torque, N·m */
  double kt;            /* torque constant at the motor, N·m/A (peak phase) */
  double gear;          /* gear ratio, motor turns per output turn */
  uint8_t reply_len;    /* reply length this firmware sends: 6, 7 or 8 bytes */
} mitcan_range;

typedef enum {
  MITCAN_MINI_CHEETAH = 0, /* mini-cheetah firmware defaults */
  MITCAN_AK80_9_V1_1,      /* T-Motor AK80-9, firmware V1.1 (6-byte reply) */
  MITCAN_AK80_9_V2,        /* CubeMars AK80-9, firmware V2 (8-byte reply) */
  MITCAN_AK80_6_V2,        /* CubeMars AK80-6, firmware V2 (8-byte reply) */
  MITCAN_COSMOS,           /* Cosmos joint, sized to the paper's Table I */
  MITCAN_NUM_ACTUATORS
} mitcan_actuator;

/* Returns the range table of actuator type a, or NULL if a is not a type. */
const mitcan_range *mitcan_range_get(mitcan_actuator a);
/* Looks a type up by its table name. Returns 0 and sets *out, or -1. */
int mitcan_range_find(const char *name, mitcan_actuator *out);

/* One MIT-mode command: tau = kp (p - q) + kd (v - qd) + t, at the output. */
typedef struct {
  double p;  /* desired position, rad */
  double v;  /* desired velocity, rad/s */
  double kp; /* N·m/rad */
  double kd; /* N·m·s/rad */
  double t;  /* feed-forward torque, N·m */
} mitcan_cmd;

/* Flags returned by mitcan_pack_cmd: which fields were clamped, and whether a
 * non-finite input forced the zero-torque command. */
enum {
  MITCAN_CLAMPED_P = 1u << 0,
  MITCAN_CLAMPED_V = 1u << 1,
  MITCAN_CLAMPED_KP = 1u << 2,
  MITCAN_CLAMPED_KD = 1u << 3,
  MITCAN_CLAMPED_T = 1u << 4,
  MITCAN_NONFINITE = 1u << 5
};

/* Packs cmd into out[8]. Each field is clamped to its range, then rounded to
 * the nearest code. If any field is NaN or ±Inf the whole command is replaced
 * by the zero-torque command (kp = kd = t = 0) and MITCAN_NONFINITE is set.
 * Returns the MITCAN_CLAMPED_* / MITCAN_NONFINITE flags (0: packed as given). */
unsigned mitcan_pack_cmd(const mitcan_range *r, const mitcan_cmd *cmd,
                         uint8_t out[MITCAN_CMD_LEN]);

/* The zero-torque command (kp = kd = t = 0, p = v = 0) for range r. The 12-bit
 * torque code nearest 0 is within half an LSB of 0 (the code has no exact 0). */
void mitcan_pack_zero_torque(const mitcan_range *r, uint8_t out[MITCAN_CMD_LEN]);

/* Inverse of mitcan_pack_cmd (what a driver board decodes). Returns 0, or
 * MITCAN_EBADLEN if len != 8. */
int mitcan_unpack_cmd(const mitcan_range *r, const uint8_t *data, size_t len,
                      mitcan_cmd *out);

/* Special frames: FF FF FF FF FF FF FF xx. */
typedef enum {
  MITCAN_SPECIAL_NONE = 0,
  MITCAN_SPECIAL_ENTER = 0xFC, /* enter motor mode */
  MITCAN_SPECIAL_EXIT = 0xFD,  /* exit motor mode */
  MITCAN_SPECIAL_ZERO = 0xFE   /* set current position as zero */
} mitcan_special;

void mitcan_pack_special(mitcan_special s, uint8_t out[MITCAN_CMD_LEN]);
/* Returns the special kind of an 8-byte frame, or MITCAN_SPECIAL_NONE. Note an
 * FF..FF FC/FD/FE frame is never produced by mitcan_pack_cmd: p = p_max with
 * kp = kp_max, kd = kd_max and t near t_max would be, so pack_cmd avoids it. */
mitcan_special mitcan_special_kind(const uint8_t *data, size_t len);

/* One parsed reply. Fields beyond the 6-byte core are valid per `has_*`. */
typedef struct {
  uint8_t id;        /* motor id, data[0] */
  uint8_t len;       /* 6, 7 or 8 */
  double p;          /* rad */
  double v;          /* rad/s */
  double t;          /* torque estimate, N·m */
  double current;    /* q-axis current, A: t / (kt * gear) */
  uint8_t has_vbus;  /* 7-byte variant */
  double vbus;       /* bus voltage, V */
  uint8_t has_temp;  /* 8-byte variant */
  int temp_c;        /* driver temperature, °C (signed byte) */
  uint8_t error;     /* driver error code (MITCAN_ERR_*) */
} mitcan_reply;

/* Driver error codes of the 8-byte reply (CubeMars V2 firmware). */
enum {
  MITCAN_ERR_NONE = 0,
  MITCAN_ERR_OVER_TEMP = 1,
  MITCAN_ERR_OVER_CURRENT = 2,
  MITCAN_ERR_OVER_VOLTAGE = 3,
  MITCAN_ERR_UNDER_VOLTAGE = 4,
  MITCAN_ERR_ENCODER = 5,
  MITCAN_ERR_PHASE_UNBALANCE = 6
};

/* Bus voltage scale of the 7-byte variant: data[6] * 0.25 V (0..63.75 V).
 * No public spec fixes this byte; this is the project's convention, shared
 * with the emulator (rt_control/can/tools/mit_motor_emu.c). */
#define MITCAN_VBUS_LSB 0.25

/* Return codes. */
#define MITCAN_OK 0
#define MITCAN_EBADLEN (-1)
#define MITCAN_ENULL (-2)

/* Parses a reply. Returns MITCAN_OK, MITCAN_EBADLEN (len not 6, 7 or 8) or
 * MITCAN_ENULL. Decoded values always lie inside the range table. */
int mitcan_parse_reply(const mitcan_range *r, const uint8_t *data, size_t len,
                       mitcan_reply *out);

/* Packs a reply of rep->len bytes (6, 7 or 8) into out; returns the length
 * written or MITCAN_EBADLEN. Used by the emulator and the tests. */
int mitcan_pack_reply(const mitcan_range *r, const mitcan_reply *rep,
                      uint8_t out[MITCAN_REPLY_MAX_LEN]);

/* Quantisation helpers (exposed for tests): x clamped to [lo, hi], then the
 * nearest of the 2^bits codes; and the inverse. */
uint32_t mitcan_float_to_uint(double x, double lo, double hi, int bits);
double mitcan_uint_to_float(uint32_t u, double lo, double hi, int bits);

#ifdef __cplusplus
}
#endif

#endif /* MITCAN_H */
