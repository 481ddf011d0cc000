/* Gait Generation (Fig. 2): library lookup and the phase / stance-leg state machine. */
#include <math.h>

#include "internal.h"
#include "rtc/rtc.h"

/* Level-ground gaits are the library entries with zero slope, in speed order (the writer
 * sorts by slope, then speed). Returns their count and fills idx. */
static int level_gaits(int idx[RTC_GAIT_MAX]) {
  int n = 0;
  for (int i = 0; i < rtc_gaitlib_count() && n < RTC_GAIT_MAX; ++i)
    if (fabs(rtc_gait_at(i)->slope) < 1e-9) idx[n++] = i;
  return n;
}

static double lerp_series(const double *v, int k, double f) { return v[k] * (1 - f) + v[k + 1] * f; }

static void sample_one(const rtc_gait *g, double s, rtc_gait_sample *o) {
  double x = s * (RTC_GAIT_NPHASE - 1);
  const double xr = floor(x + 0.5);
  if (fabs(x - xr) < 1e-9) x = xr; /* exact at the samples despite rounding in s */
  int k = (int)x;
  if (k > RTC_GAIT_NPHASE - 2) k = RTC_GAIT_NPHASE - 2;
  if (k < 0) k = 0;
  const double f = x - k, rate = (RTC_GAIT_NPHASE - 1) / g->step_time; /* d(sample)/dt */
  o->body_x = lerp_series(g->body_x, k, f);
  o->body_z = lerp_series(g->body_z, k, f);
  o->body_pitch = lerp_series(g->body_pitch, k, f);
  o->swing_x = lerp_series(g->swing_x, k, f);
  o->swing_z = lerp_series(g->swing_z, k, f);
  o->swing_pitch = lerp_series(g->swing_pitch, k, f);
  o->com_x = lerp_series(g->com_x, k, f);
  o->com_z = lerp_series(g->com_z, k, f);
  o->body_vx = (g->body_x[k + 1] - g->body_x[k]) * rate;
  o->body_vz = (g->body_z[k + 1] - g->body_z[k]) * rate;
  o->swing_vx = (g->swing_x[k + 1] - g->swing_x[k]) * rate;
  o->swing_vz = (g->swing_z[k + 1] - g->swing_z[k]) * rate;
  o->step_time = g->step_time;
  for (int j = 0; j < RTC_NJ; ++j) o->tau[j] = g->tau[k][j] * (1 - f) + g->tau[k + 1][j] * f;
}

static void mix(rtc_gait_sample *a, const rtc_gait_sample *b, double w) {
#define RTC_MIX(f) a->f = a->f * (1 - w) + b->f * w
  RTC_MIX(body_x); RTC_MIX(body_z); RTC_MIX(body_pitch);
  RTC_MIX(swing_x); RTC_MIX(swing_z); RTC_MIX(swing_pitch); RTC_MIX(com_x); RTC_MIX(com_z);
  RTC_MIX(body_vx); RTC_MIX(body_vz); RTC_MIX(swing_vx); RTC_MIX(swing_vz);
  RTC_MIX(step_time);
  for (int j = 0; j < RTC_NJ; ++j) RTC_MIX(tau[j]);
#undef RTC_MIX
}

void rtc_gait_lookup(double v, double s, rtc_gait_sample *out) {
  int idx[RTC_GAIT_MAX];
  const int n = level_gaits(idx);
  if (!(s >= 0)) s = 0;
  if (s > 1) s = 1;
  int i = 0;
  while (i < n - 2 && v > rtc_gait_at(idx[i + 1])->target_speed) ++i;
  sample_one(rtc_gait_at(idx[i]), s, out);
  if (n < 2) return;
  const double v0 = rtc_gait_at(idx[i])->target_speed, v1 = rtc_gait_at(idx[i + 1])->target_speed;
  double w = (v - v0) / (v1 - v0);
  w = w < 0 ? 0 : (w > 1 ? 1 : w);
  if (!(w > 0)) return;
  rtc_gait_sample b;
  sample_one(rtc_gait_at(idx[i + 1]), s, &b);
  mix(out, &b, w);
}

void rtc_gaitgen_init(rtc_gaitgen *g) {
  g->stance = RTC_LEFT;
  g->phase = 0;
  g->step_time = rtc_gait_at(0)->step_time;
  g->v_lookup = 0;
  g->steps = 0;
  g->just_switched = 0;
}

int rtc_gaitgen_step(rtc_gaitgen *g, const rtc_params *p, double v_lookup, int swing_contact) {
  rtc_gait_sample smp;
  rtc_gait_lookup(v_lookup, g->phase, &smp);
  g->v_lookup = v_lookup;
  g->step_time = smp.step_time;
  g->phase += p->dt / g->step_time;
  g->just_switched = 0;
  const int touchdown = swing_contact && g->phase >= p->min_phase_touchdown;
  if (!touchdown && g->phase < 1.0) return 0;
  g->stance = 1 - g->stance;
  g->phase = 0;
  g->steps++;
  g->just_switched = 1;
  return 1;
}
