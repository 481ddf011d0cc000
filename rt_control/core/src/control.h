#ifndef RTC_CONTROL_H
#define RTC_CONTROL_H
#include "rtc/rtc.h"

/* Joint-space targets of one tick (both legs), and which leg is in stance. */
typedef struct {
  double q[RTC_NJ], qd[RTC_NJ];
  double tau_ff[RTC_NJ];  /* the gait's joint torque, N m (0 when unused) */
  double ff_w;            /* share of the torque taken from tau_ff instead of tau_G, 0..1 */
  double pitch_ref;       /* posture control torso pitch target, rad */
  double gain_scale[2];   /* joint PD gain scale per leg */
  double posture_w[2];    /* share of the posture torque per leg (stance legs) */
} rtc_targets;

/* Sagittal IK of one leg for the sole at p (heading frame, relative to the torso origin)
 * with velocity v, the torso at attitude R (heading frame) and the sole pitch fp relative
 * to the torso; no range clamp. */
void rtc_leg_ik_at(const rtc_controller *c, int leg, const double R[9], const double p[3],
                   const double v[3], double fp, double q[5], double qd[5]);
/* Keeps leg targets q_target_margin inside the joint range; returns the joints clamped. */
int rtc_clamp_targets(const rtc_controller *c, int leg, double q[5], double qd[5]);
/* Rotation by pitch about the heading y axis. */
void rtc_pitch_matrix(double pitch, double R[9]);
void rtc_stand_targets(rtc_controller *c, double lateral_shift, rtc_targets *t);
void rtc_walk_targets(rtc_controller *c, const rtc_request *req, rtc_targets *t);
/* Joint Control (28) + Posture Control (29) + gravity compensation + clamp. Returns the
 * number of joints whose torque hit the limit. */
int rtc_torques(rtc_controller *c, const rtc_sensors *s, const rtc_targets *t, rtc_output *o);
#endif
