#include "rtc_inekf_kinvel.h"

#include <math.h>
#include <string.h>

#include "rtc_inekf_math.h"

void rtc_inekf_kinvel_params_default(rtc_inekf_kinvel_params *p) { p->cutoff_hz = 10.0; }

int rtc_inekf_kinvel_init(rtc_inekf_kinvel *k, const rtc_inekf_kinvel_params *p) {
  if (!(p->cutoff_hz > 0.0) || !isfinite(p->cutoff_hz)) return -1;
  k->prm = *p;
  rtc_inekf_kinvel_reset(k);
  return 0;
}

void rtc_inekf_kinvel_reset(rtc_inekf_kinvel *k) {
  memset(k->v, 0, sizeof(k->v));
  memset(k->v_raw, 0, sizeof(k->v_raw));
  k->valid = 0;
  k->nonfinite = 0;
  k->no_stance = 0;
}

/* Mean over stance feet of -R (w x fk + fk_vel); returns the foot count. */
static int stance_velocity(const double R[3][3], const double w[3], const int contact[],
                           const double fk_pos[][3], const double fk_vel[][3],
                           double out[3]) {
  int n = 0;
  double sum[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < RTC_INEKF_MAX_FEET; ++i) {
    if (!contact[i]) continue;
    double wx[3], vw[3];
    rtc_inekf_cross(w, fk_pos[i], wx);
    for (int a = 0; a < 3; ++a) wx[a] += fk_vel[i][a];
    rtc_inekf_mat3_vec(R, wx, vw);
    for (int a = 0; a < 3; ++a) sum[a] -= vw[a];
    n++;
  }
  for (int a = 0; a < 3; ++a) out[a] = n ? sum[a] / n : 0.0;
  return n;
}

int rtc_inekf_kinvel_step(rtc_inekf_kinvel *k, const double R[3][3], const double gyro[3],
                          const int contact[RTC_INEKF_MAX_FEET],
                          const double fk_pos[RTC_INEKF_MAX_FEET][3],
                          const double fk_vel[RTC_INEKF_MAX_FEET][3], double dt) {
  int ok = rtc_inekf_all_finite(&R[0][0], 9) && rtc_inekf_all_finite(gyro, 3) &&
           isfinite(dt) && dt > 0.0;
  for (int i = 0; i < RTC_INEKF_MAX_FEET; ++i)
    if (contact[i])
      ok = ok && rtc_inekf_all_finite(fk_pos[i], 3) && rtc_inekf_all_finite(fk_vel[i], 3);
  if (!ok) {
    k->nonfinite++;
    return -1;
  }
  double raw[3];
  if (!stance_velocity(R, gyro, contact, fk_pos, fk_vel, raw)) {
    k->no_stance++;
    return 0;
  }
  /* Exact discretisation of a first-order low-pass: stable for any dt. */
  const double alpha = k->valid ? 1.0 - exp(-2.0 * 3.14159265358979323846 * k->prm.cutoff_hz * dt) : 1.0;
  for (int a = 0; a < 3; ++a) {
    k->v_raw[a] = raw[a];
    k->v[a] += alpha * (raw[a] - k->v[a]);
  }
  k->valid = 1;
  return 0;
}
