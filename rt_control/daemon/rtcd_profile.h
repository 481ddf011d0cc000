/* Deterministic task input for simulation runs: a piecewise-linear speed profile and an
 * optional stand -> walk switch, both evaluated at the STATE's simulated time. In lockstep,
 * a separate REQUEST publisher races with STATE, so runs would differ; this does not.
 * Loaded once at start-up (outside the loop) into a fixed array; evaluation allocates
 * nothing. */
#ifndef RTCD_PROFILE_H
#define RTCD_PROFILE_H
#include "rtc/rtc.h"

#define RTCD_PROFILE_MAX 64 /* points */
#define RTCD_PROFILE_MAX_V 2.0 /* m/s: |v_mps| bound (as --v-target and REQUEST v_target) */

typedef struct {
  int n;                          /* points used, 0..RTCD_PROFILE_MAX */
  double t_s[RTCD_PROFILE_MAX];   /* strictly increasing, s of sim time */
  double v_mps[RTCD_PROFILE_MAX]; /* forward speed target, m/s */
  double walk_at_s;               /* < 0: never; else STAND -> WALK at this sim time, s */
} rtcd_profile;

/* Empty profile (n = 0) and no walk switch. */
void rtcd_profile_init(rtcd_profile *p);
/* Reads "t_s v_mps" pairs (whitespace or comma separated, one per line; '#' starts a
 * comment; blank lines ignored). Returns 0, or -1 with one line in err (bad number, times
 * not increasing, non-finite value, t_s < 0, |v_mps| > RTCD_PROFILE_MAX_V, more than RTCD_PROFILE_MAX points, no points). */
int rtcd_profile_load(rtcd_profile *p, const char *path, char *err, int errlen);
/* Speed at sim time t_s: linear between points, constant before the first and after the
 * last. Requires n >= 1. */
double rtcd_profile_eval(const rtcd_profile *p, double t_s);
/* Applies the profile to the Tasks input at sim time t_s: the stand -> walk switch (if
 * set), then, in WALK mode with n >= 1, v_target from the profile. */
void rtcd_profile_apply(const rtcd_profile *p, double t_s, rtc_request *req);
#endif
