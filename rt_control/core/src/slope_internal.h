/* Slope handling (private to rtc_core): the estimate and the hooks into the targets. */
#ifndef RTC_SLOPE_PRIV_H
#define RTC_SLOPE_PRIV_H
#include "rtc/rtc.h"

/* Sole pitch along the heading x (rad, + = toe up) of a foot, from the heading-frame FK
 * in m->tree (measured roll and pitch, measured joints). */
double rtc_sole_pitch(const rtc_controller *c, const rtc_measurement *m, int leg);
/* Updates c->slope from the feet that are loaded and flat (CoP near the sole centre);
 * call once m's kinematics and fz hold this tick's. */
void rtc_slope_update(rtc_controller *c, const rtc_measurement *m, const rtc_sensors *s);
/* Shears a foot target (heading frame, relative to the torso origin, m) onto m's slope:
 * a foot x ahead of the torso sits x * tan(slope) higher, so the level gait's heights
 * above the ground are kept along the slope. */
void rtc_slope_shear(const rtc_measurement *m, double p[3]);
/* The same for a target from a gait that is already on ground rising gait_tan per m
 * (rtc_gait_sample.slope_tan: an optimised slope gait, or a mix with one): only the rest,
 * tan(slope) - gait_tan, is sheared, so a slope gait is not lifted onto the slope twice. */
void rtc_slope_shear_rest(const rtc_measurement *m, double gait_tan, double p[3]);
/* Sole pitch target in the heading frame, rad: the soles parallel to m's ground. */
double rtc_slope_foot_pitch(const rtc_measurement *m);
#endif
