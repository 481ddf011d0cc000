#ifndef RTC_CONTROL_H
#define RTC_CONTROL_H
#include "rtc/rtc.h"

/* Joint-space targets of one tick (both legs), and which leg is in stance. */
typedef struct {
  double q[RTC_NJ], qd[RTC_NJ];
  double tau_ff[RTC_NJ];  /* gait feed-forward, N m (0 when unused) */
  int ff_replaces_gravity; /* 1: tau_ff is the whole model torque, tau_G is left out */
  double gain_scale[2];   /* joint PD gain scale per leg */
  double posture_w[2];    /* share of the posture torque per leg (stance legs) */
} rtc_targets;

void rtc_stand_targets(rtc_controller *c, double lateral_shift, rtc_targets *t);
void rtc_walk_targets(rtc_controller *c, const rtc_request *req, rtc_targets *t);
/* Joint Control (28) + Posture Control (29) + gravity compensation + clamp. Returns the
 * number of joints whose torque hit the limit. */
int rtc_torques(rtc_controller *c, const rtc_sensors *s, const rtc_targets *t, rtc_output *o);
#endif
