/* MIT-mode protocol codec. See mitcan.h. */
#include "mitcan.h"

#include <math.h>
#include <string.h>

#define MITCAN_PI 3.14159265358979323846

/* Range tables. Sources: mini-cheetah firmware and Cheetah-Software spine
 * defaults (P ±12.5, V ±65, KP 0..500, KD 0..5, T ±18, KT 0.08 N·m/A, GR 6);
 * CubeMars AK-series manual tables for the V2 firmware (AK80-9: V ±50,
 * T ±18; AK80-6: V ±76, T ±12), T-Motor's AK80-9 V1.1 datasheet (V ±25.64);
 * kt 0.091 N·m/A as T-Motor lists. Check them against your unit's manual.
 * The Cosmos actuator takes its T and V ranges from the paper's Table I
 * (±200 N·m, ±3π rad/s); its kt and gear are assumptions of this project
 * (a 36:1 drive of a 0.14 N·m/A motor reaches 200 N·m at ~40 A). */
static const mitcan_range k_ranges[MITCAN_NUM_ACTUATORS] = {
    [MITCAN_MINI_CHEETAH] = {"mini-cheetah", -12.5, 12.5, -65.0, 65.0, 0.0,
                             500.0, 0.0, 5.0, -18.0, 18.0, 0.08, 6.0, 6},
    [MITCAN_AK80_9_V1_1] = {"ak80-9-v1.1", -12.5, 12.5, -25.64, 25.64, 0.0,
                            500.0, 0.0, 5.0, -18.0, 18.0, 0.091, 9.0, 6},
    [MITCAN_AK80_9_V2] = {"ak80-9-v2", -12.5, 12.5, -50.0, 50.0, 0.0, 500.0,
                          0.0, 5.0, -18.0, 18.0, 0.091, 9.0, 8},
    [MITCAN_AK80_6_V2] = {"ak80-6-v2", -12.5, 12.5, -76.0, 76.0, 0.0, 500.0,
                          0.0, 5.0, -12.0, 12.0, 0.091, 6.0, 8},
    [MITCAN_COSMOS] = {"cosmos", -12.5, 12.5, -3.0 * MITCAN_PI, 3.0 * MITCAN_PI, 0.0,
                       1000.0, 0.0, 20.0, -200.0, 200.0, 0.14, 36.0, 6},
};

const mitcan_range *mitcan_range_get(mitcan_actuator a) {
  if ((unsigned)a >= (unsigned)MITCAN_NUM_ACTUATORS) return NULL; /* also < 0 */
  return &k_ranges[a];
}

int mitcan_range_find(const char *name, mitcan_actuator *out) {
  if (!name || !out) return -1;
  for (int i = 0; i < MITCAN_NUM_ACTUATORS; ++i) {
    if (strcmp(name, k_ranges[i].name) == 0) {
      *out = (mitcan_actuator)i;
      return 0;
    }
  }
  return -1;
}

/* The reference firmware's float_to_uint is (int)((x-min)*(2^b-1)/span): it
 * truncates, so the round trip errs by up to one LSB, and it does not clamp,
 * so an out-of-range value wraps into the neighbouring bit fields. Here the
 * value is clamped first and rounded to nearest: error <= half an LSB. NaN
 * maps to the lowest code; callers reject non-finite input before this. */
uint32_t mitcan_float_to_uint(double x, double lo, double hi, int bits) {
  const double top = (double)((1u << bits) - 1u);
  if (!(x > lo)) return 0u; /* also catches NaN */
  if (x >= hi) return (uint32_t)top;
  double u = floor((x - lo) * top / (hi - lo) + 0.5);
  if (u > top) u = top;
  return (uint32_t)u;
}

double mitcan_uint_to_float(uint32_t u, double lo, double hi, int bits) {
  const double top = (double)((1u << bits) - 1u);
  return (double)u * (hi - lo) / top + lo;
}

static unsigned clamp_flag(double x, double lo, double hi, unsigned flag) {
  return (x < lo || x > hi) ? flag : 0u;
}

static int cmd_finite(const mitcan_cmd *c) {
  return isfinite(c->p) && isfinite(c->v) && isfinite(c->kp) &&
         isfinite(c->kd) && isfinite(c->t);
}

static void put_fields(uint8_t o[8], uint32_t p, uint32_t v, uint32_t kp,
                       uint32_t kd, uint32_t t) {
  o[0] = (uint8_t)(p >> 8);
  o[1] = (uint8_t)(p & 0xFFu);
  o[2] = (uint8_t)(v >> 4);
  o[3] = (uint8_t)(((v & 0xFu) << 4) | (kp >> 8));
  o[4] = (uint8_t)(kp & 0xFFu);
  o[5] = (uint8_t)(kd >> 4);
  o[6] = (uint8_t)(((kd & 0xFu) << 4) | (t >> 8));
  o[7] = (uint8_t)(t & 0xFFu);
}

static unsigned pack_fields(const mitcan_range *r, const mitcan_cmd *c,
                            uint8_t out[8]) {
  unsigned f = clamp_flag(c->p, r->p_min, r->p_max, MITCAN_CLAMPED_P) |
               clamp_flag(c->v, r->v_min, r->v_max, MITCAN_CLAMPED_V) |
               clamp_flag(c->kp, r->kp_min, r->kp_max, MITCAN_CLAMPED_KP) |
               clamp_flag(c->kd, r->kd_min, r->kd_max, MITCAN_CLAMPED_KD) |
               clamp_flag(c->t, r->t_min, r->t_max, MITCAN_CLAMPED_T);
  uint32_t t = mitcan_float_to_uint(c->t, r->t_min, r->t_max, MITCAN_T_BITS);
  put_fields(out, mitcan_float_to_uint(c->p, r->p_min, r->p_max, MITCAN_P_BITS),
             mitcan_float_to_uint(c->v, r->v_min, r->v_max, MITCAN_V_BITS),
             mitcan_float_to_uint(c->kp, r->kp_min, r->kp_max, MITCAN_KP_BITS),
             mitcan_float_to_uint(c->kd, r->kd_min, r->kd_max, MITCAN_KD_BITS),
             t);
  /* All fields at their maxima would read as a special frame (FF.. FC/FD/FE)
   * and switch the driver's mode: step the torque code below them. */
  if (mitcan_special_kind(out, MITCAN_CMD_LEN) != MITCAN_SPECIAL_NONE) {
    out[7] = 0xFB;
    f |= MITCAN_CLAMPED_T;
  }
  return f;
}

void mitcan_pack_zero_torque(const mitcan_range *r, uint8_t out[8]) {
  const mitcan_cmd zero = {0.0, 0.0, 0.0, 0.0, 0.0};
  (void)pack_fields(r, &zero, out);
}

unsigned mitcan_pack_cmd(const mitcan_range *r, const mitcan_cmd *cmd,
                         uint8_t out[8]) {
  if (!cmd_finite(cmd)) {
    mitcan_pack_zero_torque(r, out);
    return MITCAN_NONFINITE;
  }
  return pack_fields(r, cmd, out);
}

int mitcan_unpack_cmd(const mitcan_range *r, const uint8_t *d, size_t len,
                      mitcan_cmd *out) {
  if (!r || !d || !out) return MITCAN_ENULL;
  if (len != MITCAN_CMD_LEN) return MITCAN_EBADLEN;
  uint32_t p = ((uint32_t)d[0] << 8) | d[1];
  uint32_t v = ((uint32_t)d[2] << 4) | (d[3] >> 4);
  uint32_t kp = ((uint32_t)(d[3] & 0xFu) << 8) | d[4];
  uint32_t kd = ((uint32_t)d[5] << 4) | (d[6] >> 4);
  uint32_t t = ((uint32_t)(d[6] & 0xFu) << 8) | d[7];
  out->p = mitcan_uint_to_float(p, r->p_min, r->p_max, MITCAN_P_BITS);
  out->v = mitcan_uint_to_float(v, r->v_min, r->v_max, MITCAN_V_BITS);
  out->kp = mitcan_uint_to_float(kp, r->kp_min, r->kp_max, MITCAN_KP_BITS);
  out->kd = mitcan_uint_to_float(kd, r->kd_min, r->kd_max, MITCAN_KD_BITS);
  out->t = mitcan_uint_to_float(t, r->t_min, r->t_max, MITCAN_T_BITS);
  return MITCAN_OK;
}

void mitcan_pack_special(mitcan_special s, uint8_t out[8]) {
  memset(out, 0xFF, MITCAN_CMD_LEN);
  out[7] = (uint8_t)s;
}

mitcan_special mitcan_special_kind(const uint8_t *d, size_t len) {
  if (!d || len != MITCAN_CMD_LEN) return MITCAN_SPECIAL_NONE;
  for (int i = 0; i < 7; ++i) {
    if (d[i] != 0xFF) return MITCAN_SPECIAL_NONE;
  }
  if (d[7] == MITCAN_SPECIAL_ENTER || d[7] == MITCAN_SPECIAL_EXIT ||
      d[7] == MITCAN_SPECIAL_ZERO) {
    return (mitcan_special)d[7];
  }
  return MITCAN_SPECIAL_NONE;
}

int mitcan_parse_reply(const mitcan_range *r, const uint8_t *d, size_t len,
                       mitcan_reply *out) {
  if (!r || !d || !out) return MITCAN_ENULL;
  if (len < MITCAN_REPLY_MIN_LEN || len > MITCAN_REPLY_MAX_LEN) {
    return MITCAN_EBADLEN;
  }
  memset(out, 0, sizeof *out);
  out->id = d[0];
  out->len = (uint8_t)len;
  uint32_t p = ((uint32_t)d[1] << 8) | d[2];
  uint32_t v = ((uint32_t)d[3] << 4) | (d[4] >> 4);
  uint32_t t = ((uint32_t)(d[4] & 0xFu) << 8) | d[5];
  out->p = mitcan_uint_to_float(p, r->p_min, r->p_max, MITCAN_P_BITS);
  out->v = mitcan_uint_to_float(v, r->v_min, r->v_max, MITCAN_V_BITS);
  out->t = mitcan_uint_to_float(t, r->t_min, r->t_max, MITCAN_T_BITS);
  out->current = out->t / (r->kt * r->gear);
  if (len == 7) {
    out->has_vbus = 1;
    out->vbus = d[6] * MITCAN_VBUS_LSB;
  } else if (len == 8) {
    out->has_temp = 1;
    out->temp_c = (int)(int8_t)d[6];
    out->error = d[7];
  }
  return MITCAN_OK;
}

int mitcan_pack_reply(const mitcan_range *r, const mitcan_reply *rep,
                      uint8_t out[MITCAN_REPLY_MAX_LEN]) {
  if (!r || !rep || !out) return MITCAN_ENULL;
  if (rep->len < MITCAN_REPLY_MIN_LEN || rep->len > MITCAN_REPLY_MAX_LEN) {
    return MITCAN_EBADLEN;
  }
  uint32_t p = mitcan_float_to_uint(rep->p, r->p_min, r->p_max, MITCAN_P_BITS);
  uint32_t v = mitcan_float_to_uint(rep->v, r->v_min, r->v_max, MITCAN_V_BITS);
  uint32_t t = mitcan_float_to_uint(rep->t, r->t_min, r->t_max, MITCAN_T_BITS);
  out[0] = rep->id;
  out[1] = (uint8_t)(p >> 8);
  out[2] = (uint8_t)(p & 0xFFu);
  out[3] = (uint8_t)(v >> 4);
  out[4] = (uint8_t)(((v & 0xFu) << 4) | (t >> 8));
  out[5] = (uint8_t)(t & 0xFFu);
  if (rep->len == 7) {
    double vb = rep->vbus / MITCAN_VBUS_LSB;
    out[6] = (uint8_t)(vb > 255.0 ? 255 : (vb > 0.0 ? floor(vb + 0.5) : 0));
  } else if (rep->len == 8) {
    int tc = rep->temp_c < -128 ? -128 : (rep->temp_c > 127 ? 127 : rep->temp_c);
    out[6] = (uint8_t)(int8_t)tc;
    out[7] = rep->error;
  }
  return rep->len;
}
