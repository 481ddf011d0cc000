/* Foot contact from the ankle force/torque cell's normal force, with a
 * threshold pair (hysteresis) and an optional debounce. Caller-owned state. */
#ifndef RTC_INEKF_CONTACT_H
#define RTC_INEKF_CONTACT_H

#include <stdint.h>

#include "rtc_inekf.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double f_on;   /* N: normal force above which a free foot becomes a contact, default 60 */
  double f_off;  /* N: normal force below which a contact is released, default 20 (< f_on) */
  int debounce;  /* ticks the new condition must hold before switching, default 2 (0 = none) */
} rtc_inekf_contact_params;

typedef struct {
  rtc_inekf_contact_params prm;
  int state[RTC_INEKF_MAX_FEET];   /* 1 = in contact */
  int pending[RTC_INEKF_MAX_FEET]; /* consecutive ticks the switch condition held */
  uint32_t nonfinite;              /* non-finite force samples (state held) */
  uint32_t switches;               /* contact changes, both feet */
} rtc_inekf_contact;

void rtc_inekf_contact_params_default(rtc_inekf_contact_params *p);
/* Returns 0, or -1 if f_off > f_on, a threshold is non-finite or debounce < 0. */
int rtc_inekf_contact_init(rtc_inekf_contact *c, const rtc_inekf_contact_params *p);
/* All feet free, counters cleared. */
void rtc_inekf_contact_reset(rtc_inekf_contact *c);
/* fz[i]: normal force on foot i, N, positive when the ground pushes the foot up.
 * contact_out[i] (may alias c->state): 1 in contact, 0 free. A non-finite
 * sample holds that foot's state and is counted. */
void rtc_inekf_contact_step(rtc_inekf_contact *c, const double fz[RTC_INEKF_MAX_FEET],
                            int contact_out[RTC_INEKF_MAX_FEET]);

#ifdef __cplusplus
}
#endif
#endif
