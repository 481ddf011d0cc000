/* Ground slope under the robot, estimated from the loaded foot (the sole lies flat on the
 * ground): the sole's pitch in the heading frame, i.e. the IMU attitude composed with the
 * leg's forward kinematics. No task input: the controller measures the slope itself. */
#ifndef RTC_SLOPE_H
#define RTC_SLOPE_H

#define RTC_SLOPE_TC 0.5        /* low-pass time constant of the estimate, s */
#define RTC_SLOPE_MAX 0.35      /* estimates are clamped to +-this, rad (20 deg) */
#define RTC_SLOPE_MIN_LOAD 0.35 /* a foot's pitch counts once it carries this share of m g */
/* ... and only while its centre of pressure (from the ankle F/T) is this close to the
 * sole centre, m, with a weight falling as (1 - |cop| / band)^2: a foot that tips about an
 * edge, or rocks on the soft contact under an ankle torque, is not flat, and following
 * it would feed back on itself (the ankle target follows the estimate). It still does a
 * little: walking 0.2 m/s up 5 deg the estimate crept down 0.02 deg/s with a 6 mm band
 * (4.65 deg after 17 s), 0.01 deg/s with 3 mm. */
#define RTC_SLOPE_COP_BAND 0.003
/* Walking: the stance foot counts between these step phases (mid stance). From 0.3: the
 * gaits land heel first at their sole pitch, and the foot still rolled flat until then
 * (from 0.2, 4.69 deg measured under 5 deg at 0.4 m/s after 15 s; from 0.3, 4.98). */
#define RTC_SLOPE_PHASE_MIN 0.3
#define RTC_SLOPE_PHASE_MAX 0.7

typedef struct {
  double est;  /* ground pitch along the heading x axis, rad, + = uphill ahead */
  double tan;  /* tan(est) */
  int valid;   /* 0 before the first tick, whose mean sole pitch is taken as is: the robot
                  starts with its soles on the ground. Kept across RESET (a measurement
                  of the ground, not a fault state). */
  double cop_x[2]; /* centre of pressure ahead of the sole centre [left, right], m */
} rtc_slope;

#endif
