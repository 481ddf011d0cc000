#ifndef RTC_MEASURE_H
#define RTC_MEASURE_H
#include "rtc/rtc.h"
/* Writes this tick's measurement m from the sensors, and updates the state that filters
 * the measurements (c->v_filt, c->slope), whose outputs m carries. */
void rtc_measure(rtc_controller *c, const rtc_sensors *s, rtc_measurement *m);
#endif
