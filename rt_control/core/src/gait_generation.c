/* Gait Generation (Fig. 2): library lookup and the phase / stance-leg state machine. */
#include <math.h>

#include "internal.h"
#include "rtc/rtc.h"
#include "rtc/slope.h"

/* The library holds families of gaits, one per ground slope, each in speed order (the
 * writer sorts by slope, then speed). Positions in every gait are in the optimiser's
 * world frame, relative to the stance sole: z vertical, x horizontal along the walk, so a
 * slope gait's swing foot already lands x * tan(slope) higher (offline_opt/app/export.cpp).
 * Fills idx with the gaits of slope `slope` (to 1e-9 rad); returns their count, or -1 if
 * the family is unusable (speeds not strictly increasing, a step time not positive). */
static int family(const rtc_gait *lib, int n, double slope, int idx[RTC_GAIT_MAX]) {
  int m = 0;
  for (int i = 0; i < n && m < RTC_GAIT_MAX; ++i) {
    if (!(fabs(lib[i].slope - slope) < 1e-9)) continue;
    const double v = lib[i].target_speed, T = lib[i].step_time;
    if (!isfinite(v) || !(T > 0) || !isfinite(T)) return -1;
    if (m > 0 && !(v > lib[idx[m - 1]].target_speed)) return -1;
    idx[m++] = i;
  }
  return m;
}

/* The uphill slope family the lookup blends toward: the smallest positive finite slope in
 * the library, rad (0 if there is none). Downhill families are not used (none exported;
 * a downhill slope is served by the level family and the shear). */
static double uphill_slope(const rtc_gait *lib, int n) {
  double best = 0;
  for (int i = 0; i < n; ++i) {
    const double sl = lib[i].slope;
    if (sl > 1e-9 && isfinite(sl) && (best == 0 || sl < best)) best = sl;
  }
  return best;
}

/* Adds the two speed neighbours of v in family idx[0..m-1] to pick with total weight w. */
static void add_speed_pair(const rtc_gait *lib, const int *idx, int m, double v, double w,
                           rtc_gait_pick *pick) {
  int i = 0;
  while (i < m - 2 && v > lib[idx[i + 1]].target_speed) ++i;
  double f = 0;
  if (m >= 2) {
    const double v0 = lib[idx[i]].target_speed, v1 = lib[idx[i + 1]].target_speed;
    f = (v - v0) / (v1 - v0);
    f = f > 0 ? (f < 1 ? f : 1) : 0; /* also NaN -> 0 */
  }
  const double ws[2] = {w * (1 - f), w * f};
  for (int k = 0; k < 2 && k < m; ++k) {
    if (!(ws[k] > 0)) continue;
    pick->idx[pick->n] = idx[i + k];
    pick->w[pick->n] = ws[k];
    pick->n++;
  }
}

rtc_gait_slope_status rtc_gait_select(const rtc_gait *lib, int n, double v, double slope,
                                      rtc_gait_pick *pick) {
  int lv[RTC_GAIT_MAX], sl[RTC_GAIT_MAX];
  pick->n = 0;
  pick->slope_tan = 0;
  pick->slope_weight = 0;
  if (n > RTC_GAIT_MAX) n = RTC_GAIT_MAX;
  if (!isfinite(v)) v = 0;
  const int m_lv = family(lib, n, 0.0, lv);
  if (m_lv < 1) { /* no usable level family: the first gait, as it is */
    pick->idx[0] = 0;
    pick->w[0] = 1;
    pick->n = 1;
    pick->slope_tan = n > 0 && isfinite(lib[0].slope) ? tan(lib[0].slope) : 0;
    return RTC_GAIT_SLOPE_NONE;
  }
  const double s5 = uphill_slope(lib, n);
  rtc_gait_slope_status status = RTC_GAIT_SLOPE_NONE;
  int m_sl = 0;
  if (s5 > 0) {
    m_sl = s5 <= RTC_SLOPE_MAX ? family(lib, n, s5, sl) : -1;
    status = m_sl >= 1 ? RTC_GAIT_SLOPE_OK : RTC_GAIT_SLOPE_REJECTED;
  }
  double ws = 0;
  if (status == RTC_GAIT_SLOPE_OK && slope > 0) {
    ws = slope / s5;
    ws = ws < 1 ? ws : 1;
    /* Above the slope family's fastest gait, fade back to the level family over
     * RTC_GAIT_SLOPE_FADE_V instead of replaying a slower gait. */
    const double over = (v - lib[sl[m_sl - 1]].target_speed) / RTC_GAIT_SLOPE_FADE_V;
    if (over > 0) ws *= over < 1 ? 1 - over : 0;
  }
  if (!(ws > 0)) ws = 0;
  add_speed_pair(lib, lv, m_lv, v, 1 - ws, pick);
  if (ws > 0) add_speed_pair(lib, sl, m_sl, v, ws, pick);
  pick->slope_weight = ws;
  pick->slope_tan = ws * tan(s5);
  return status;
}

/* Cubic Hermite between samples k and k+1 with central-difference slopes (Catmull-Rom),
 * so that positions and their rates are continuous in phase. Linear interpolation makes
 * the rates a staircase: each jump, through the joint PD's damping, is a torque step, and
 * at 1 m/s the swing leg rang at the sample rate (~70 Hz, +-20 N m at the knee).
 * Returns the value; *d its derivative per sample. */
static double hermite_series(const double *v, int k, double f, double *d) {
  const int n = RTC_GAIT_NPHASE;
  const double m0 = k > 0 ? 0.5 * (v[k + 1] - v[k - 1]) : v[k + 1] - v[k];
  const double m1 = k + 2 < n ? 0.5 * (v[k + 2] - v[k]) : v[k + 1] - v[k];
  const double f2 = f * f, f3 = f2 * f, dv = v[k + 1] - v[k];
  if (d) *d = (6 * f - 6 * f2) * dv + (1 - 4 * f + 3 * f2) * m0 + (3 * f2 - 2 * f) * m1;
  return v[k] + dv * (3 * f2 - 2 * f3) + m0 * (f - 2 * f2 + f3) + m1 * (f3 - f2);
}

static void sample_one(const rtc_gait *g, double s, rtc_gait_sample *o) {
  double x = s * (RTC_GAIT_NPHASE - 1);
  const double xr = floor(x + 0.5);
  if (fabs(x - xr) < 1e-9) x = xr; /* exact at the samples despite rounding in s */
  int k = (int)x;
  if (k > RTC_GAIT_NPHASE - 2) k = RTC_GAIT_NPHASE - 2;
  if (k < 0) k = 0;
  const double f = x - k, rate = (RTC_GAIT_NPHASE - 1) / g->step_time; /* d(sample)/dt */
  double d;
  o->body_x = hermite_series(g->body_x, k, f, &d);
  o->body_vx = d * rate;
  o->body_z = hermite_series(g->body_z, k, f, &d);
  o->body_vz = d * rate;
  o->swing_x = hermite_series(g->swing_x, k, f, &d);
  o->swing_vx = d * rate;
  o->swing_z = hermite_series(g->swing_z, k, f, &d);
  o->swing_vz = d * rate;
  o->body_pitch = hermite_series(g->body_pitch, k, f, 0);
  o->swing_pitch = hermite_series(g->swing_pitch, k, f, 0);
  o->com_x = hermite_series(g->com_x, k, f, 0);
  o->com_z = hermite_series(g->com_z, k, f, 0);
  o->swing_y = hermite_series(g->swing_y, k, f, 0);
  o->com_y = hermite_series(g->com_y, k, f, &d);
  o->com_vy = d * rate;
  o->step_time = g->step_time;
  for (int j = 0; j < RTC_NJ; ++j) o->tau[j] = g->tau[k][j] * (1 - f) + g->tau[k + 1][j] * f;
}

static void mix(rtc_gait_sample *a, const rtc_gait_sample *b, double w) {
#define RTC_MIX(f) a->f = a->f * (1 - w) + b->f * w
  RTC_MIX(body_x); RTC_MIX(body_z); RTC_MIX(body_pitch);
  RTC_MIX(swing_x); RTC_MIX(swing_z); RTC_MIX(swing_pitch); RTC_MIX(com_x); RTC_MIX(com_z);
  RTC_MIX(swing_y); RTC_MIX(com_y); RTC_MIX(com_vy);
  RTC_MIX(body_vx); RTC_MIX(body_vz); RTC_MIX(swing_vx); RTC_MIX(swing_vz);
  RTC_MIX(step_time);
  for (int j = 0; j < RTC_NJ; ++j) RTC_MIX(tau[j]);
#undef RTC_MIX
}

void rtc_gait_sample_pick(const rtc_gaitlib *lib, const rtc_gait_pick *pick, double s,
                          rtc_gait_sample *out) {
  if (!(s >= 0)) s = 0;
  if (s > 1) s = 1;
  sample_one(&lib->gaits[pick->idx[0]], s, out);
  /* Mixing in order with w_k / (w_0 + ... + w_k) gives the weighted mean. */
  double acc = pick->w[0];
  for (int k = 1; k < pick->n; ++k) {
    acc += pick->w[k];
    if (!(acc > 0)) continue;
    rtc_gait_sample b;
    sample_one(&lib->gaits[pick->idx[k]], s, &b);
    mix(out, &b, pick->w[k] / acc);
  }
  out->slope_tan = pick->slope_tan;
}

rtc_gait_slope_status rtc_gait_lookup(const rtc_gaitlib *lib, double v, double slope, double s,
                                      rtc_gait_sample *out) {
  rtc_gait_pick pick;
  const rtc_gait_slope_status status = rtc_gait_select(lib->gaits, lib->count, v, slope, &pick);
  rtc_gait_sample_pick(lib, &pick, s, out);
  return status;
}

void rtc_gait_generation_init(rtc_gait_generation *g, const rtc_gaitlib *lib) {
  g->stance = RTC_LEFT;
  g->phase = 0;
  g->step_time = lib->gaits[0].step_time;
  g->v_lookup = 0;
  g->slope = 0;
  g->pick_status = rtc_gait_select(lib->gaits, lib->count, 0, 0, &g->pick);
  g->steps = 0;
  g->just_switched = 0;
}

/* One field of pick's mix, as rtc_gait_sample_pick mixes it (same order and arithmetic),
 * without sampling the rest of the gaits: the clock needs only the step time, the lateral
 * foothold only the landing y. */
static double pick_mix(const rtc_gaitlib *lib, const rtc_gait_pick *pick,
                       double (*field)(const rtc_gait *)) {
  double v = field(&lib->gaits[pick->idx[0]]), acc = pick->w[0];
  for (int k = 1; k < pick->n; ++k) {
    acc += pick->w[k];
    if (!(acc > 0)) continue;
    const double w = pick->w[k] / acc;
    v = v * (1 - w) + field(&lib->gaits[pick->idx[k]]) * w;
  }
  return v;
}

static double step_time_of(const rtc_gait *g) { return g->step_time; }

/* sample_one's arithmetic at s = 1 (the last interval, f = 1). */
static double landing_y_of(const rtc_gait *g) {
  return hermite_series(g->swing_y, RTC_GAIT_NPHASE - 2, 1.0, 0);
}

static double pick_step_time(const rtc_gaitlib *lib, const rtc_gait_pick *pick) {
  return pick_mix(lib, pick, step_time_of);
}

double rtc_gait_landing_y(const rtc_gaitlib *lib, const rtc_gait_pick *pick) {
  return pick_mix(lib, pick, landing_y_of);
}

int rtc_gait_generation_step(rtc_gait_generation *g, const rtc_gaitlib *lib, const rtc_params *p,
                             double v_lookup, double slope, int swing_contact) {
  g->pick_status = rtc_gait_select(lib->gaits, lib->count, v_lookup, slope, &g->pick);
  g->v_lookup = v_lookup;
  g->slope = slope;
  g->step_time = pick_step_time(lib, &g->pick);
  g->phase += p->dt / g->step_time;
  g->just_switched = 0;
  const int touchdown = swing_contact && g->phase >= p->min_phase_touchdown;
  if (!touchdown && g->phase < 1.0) return 0;
  g->stance = g->stance == RTC_LEFT ? RTC_RIGHT : RTC_LEFT;
  g->phase = 0;
  g->steps++;
  g->just_switched = 1;
  return 1;
}
