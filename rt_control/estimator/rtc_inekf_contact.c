#include "rtc_inekf_contact.h"

#include <math.h>
#include <string.h>

void rtc_inekf_contact_params_default(rtc_inekf_contact_params *p) {
  p->f_on = 60.0;
  p->f_off = 20.0;
  p->debounce = 2;
}

int rtc_inekf_contact_init(rtc_inekf_contact *c, const rtc_inekf_contact_params *p) {
  if (!isfinite(p->f_on) || !isfinite(p->f_off) || p->f_off > p->f_on || p->debounce < 0)
    return -1;
  c->prm = *p;
  rtc_inekf_contact_reset(c);
  return 0;
}

void rtc_inekf_contact_reset(rtc_inekf_contact *c) {
  memset(c->state, 0, sizeof(c->state));
  memset(c->pending, 0, sizeof(c->pending));
  c->nonfinite = 0;
  c->switches = 0;
}

void rtc_inekf_contact_step(rtc_inekf_contact *c, const double fz[RTC_INEKF_MAX_FEET],
                            int contact_out[RTC_INEKF_MAX_FEET]) {
  for (int i = 0; i < RTC_INEKF_MAX_FEET; ++i) {
    if (!isfinite(fz[i])) {
      c->nonfinite++;
    } else {
      /* Between f_off and f_on nothing changes: that band is the hysteresis. */
      const int want = c->state[i] ? !(fz[i] < c->prm.f_off) : (fz[i] > c->prm.f_on);
      if (want != c->state[i]) {
        if (++c->pending[i] > c->prm.debounce) {
          c->state[i] = want;
          c->pending[i] = 0;
          c->switches++;
        }
      } else {
        c->pending[i] = 0;
      }
    }
    contact_out[i] = c->state[i];
  }
}
