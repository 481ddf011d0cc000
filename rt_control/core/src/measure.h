#ifndef RTC_MEASURE_H
#define RTC_MEASURE_H
#include "rtc/rtc.h"
/* Writes this tick's c->meas, and the state that filters the measurements (c->v_filt,
 * c->slope). */
void rtc_measure(rtc_controller *c, const rtc_sensors *s);
#endif
