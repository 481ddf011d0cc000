/* The one translation unit that includes the generated gait library. */
#include "cosmos_gaitlib.h"
#include "rtc_gaitlib.h"

const rtc_robot_params *rtc_robot(void) { return &rtc_gaitlib_robot; }
const rtc_gaitlib *rtc_gaitlib_default(void) {
  static const rtc_gaitlib lib = {rtc_gaitlib_gaits, RTC_GAIT_COUNT};
  return &lib;
}
int rtc_gaitlib_count(void) { return RTC_GAIT_COUNT; }
unsigned long rtc_gaitlib_bytes(void) {
  return (unsigned long)(sizeof rtc_gaitlib_gaits + sizeof rtc_gaitlib_robot);
}
const rtc_gait *rtc_gait_at(int i) { return &rtc_gaitlib_gaits[i]; }
const rtc_gait_provenance *rtc_gait_provenance_at(int i) { return &rtc_gaitlib_provenance[i]; }
