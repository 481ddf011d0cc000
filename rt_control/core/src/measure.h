#ifndef RTC_MEASURE_H
#define RTC_MEASURE_H
#include "rtc/rtc.h"
/* Fills c->rpy, rpy_rate, tilt, tree, foot, com, v_now, v_filt, fz, contact. */
void rtc_measure(rtc_controller *c, const rtc_sensors *s);
#endif
