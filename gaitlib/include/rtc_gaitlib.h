/* The compiled-in gait library (cosmos_gaitlib.h) as C accessors: the one translation
 * unit that includes the generated header is gaitlib/src/gaitlib.c, so its arrays exist
 * once in an image. No allocation; everything returned is static and const. */
#ifndef RTC_GAITLIB_H
#define RTC_GAITLIB_H
#include "rtc_gaitlib_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Robot parameters the library was generated for (models/cosmos.xml): the robot to pass
 * to rtc_init and rtc_velest_init. */
const rtc_robot_params *rtc_robot(void);
/* The compiled-in gaits as one library, to pass to rtc_init. */
const rtc_gaitlib *rtc_gaitlib_default(void);
/* Number of gaits, and the library's static size in bytes (gaits + robot). */
int rtc_gaitlib_count(void);
unsigned long rtc_gaitlib_bytes(void);
/* Gait i, 0 <= i < rtc_gaitlib_count(); the gaits are contiguous from rtc_gait_at(0). */
const rtc_gait *rtc_gait_at(int i);
/* Provenance of gait i (name, solver status, iterations, violation). */
const rtc_gait_provenance *rtc_gait_provenance_at(int i);

#ifdef __cplusplus
}
#endif
#endif
