#ifndef RTC_CONTROL_H
#define RTC_CONTROL_H
#include "rtc/rtc.h"

/* Joint-space targets of one tick (both legs), and which leg is in stance. */
typedef struct {
  double q[RTC_NJ], qd[RTC_NJ];
  double tau_ff[RTC_NJ];  /* gait feed-forward, N m (0 when unused) */
  double gain_scale[2];   /* joint PD gain scale per leg */
  double posture_w[2];    /* share of the posture torque per leg (stance legs) */
} rtc_targets;

/* Inverse Kinematics block: joint targets putting leg's sole at p (heading frame,
 * relative to the torso origin, m) with velocity v (m/s). world_placed = 1 places the
 * foot in the heading frame given the measured attitude (swing leg); 0 assumes the torso
 * upright, which makes the stance leg's PD hold the torso upright (stance legs). */
void rtc_leg_targets(const rtc_controller *c, int leg, const double p[3], const double v[3],
                     int world_placed, double q[5], double qd[5]);
void rtc_stand_targets(rtc_controller *c, double lateral_shift, rtc_targets *t);
void rtc_walk_targets(rtc_controller *c, const rtc_request *req, rtc_targets *t);
/* Joint Control (28) + Posture Control (29) + gravity compensation + clamp. Returns the
 * number of joints whose torque hit the limit. */
int rtc_torques(rtc_controller *c, const rtc_sensors *s, const rtc_targets *t, rtc_output *o);
#endif
