#ifndef RTC_ESTIMATE_H
#define RTC_ESTIMATE_H
#include "rtc/rtc.h"
/* Fills c->rpy, rpy_rate, tilt, tree, foot, com, v_now, v_filt, fz, contact. */
void rtc_estimate(rtc_controller *c, const rtc_sensors *s);
#endif
