/* Private to rtc_core. */
#ifndef RTC_INTERNAL_H
#define RTC_INTERNAL_H
#include "rtc_gaitlib_types.h"
#define RTC_GAIT_MAX 64 /* most gaits the lookup scans */
#endif
