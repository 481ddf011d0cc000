/* Baseline velocity estimator for comparison with the InEKF: stance-leg
 * kinematic velocity v = -R (w x fk + J qdot), averaged over stance feet and
 * low-pass filtered (first order). Caller-owned state, no allocation. */
#ifndef RTC_INEKF_KINVEL_H
#define RTC_INEKF_KINVEL_H

#include <stdint.h>

#include "rtc_inekf.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double cutoff_hz; /* low-pass corner frequency, Hz, default 10 */
} rtc_inekf_kinvel_params;

typedef struct {
  rtc_inekf_kinvel_params prm;
  double v[3];        /* filtered world velocity of the IMU, m/s */
  double v_raw[3];    /* last unfiltered value, m/s */
  int valid;          /* 0 until a first stance sample was seen */
  uint32_t nonfinite; /* rejected ticks (non-finite input), estimate held */
  uint32_t no_stance; /* ticks without a stance foot, estimate held */
} rtc_inekf_kinvel;

void rtc_inekf_kinvel_params_default(rtc_inekf_kinvel_params *p);
/* Returns 0, or -1 if cutoff_hz is not positive and finite. */
int rtc_inekf_kinvel_init(rtc_inekf_kinvel *k, const rtc_inekf_kinvel_params *p);
void rtc_inekf_kinvel_reset(rtc_inekf_kinvel *k);
/* R: body->world rotation (e.g. the InEKF's); gyro: body rate, rad/s (bias
 * removed if known); fk_pos[i]: foot position in the body frame, m;
 * fk_vel[i] = J_i qdot: foot velocity in the body frame from joint motion, m/s;
 * dt: s. Feet with contact[i] == 0 are ignored. Returns 0, or -1 if the
 * tick was rejected (non-finite input; estimate held). */
int rtc_inekf_kinvel_step(rtc_inekf_kinvel *k, const double R[3][3], const double gyro[3],
                          const int contact[RTC_INEKF_MAX_FEET],
                          const double fk_pos[RTC_INEKF_MAX_FEET][3],
                          const double fk_vel[RTC_INEKF_MAX_FEET][3], double dt);

#ifdef __cplusplus
}
#endif
#endif
