#ifndef RTC_CONTROL_H
#define RTC_CONTROL_H
#include "rtc/rtc.h"

/* One tick's output of the targets blocks (rtc_stand_targets, rtc_walk_targets), the
 * input of rtc_torques. */
typedef struct {
  double q[RTC_NJ], qd[RTC_NJ];
  double tau_gait[RTC_NJ]; /* the gait's joint torque for this stance (rtc_gait_sample.tau
                              mirrored), N m; 0 when standing. Not the motor command's
                              tau_ff, which rtc_torques makes of all the terms. */
  double gait_w;          /* share of the torque taken from tau_gait instead of tau_G, 0..1 */
  double support_w[2];    /* weight carried by each leg, 0..1: tau_G's sole forces */
  double pitch_ref;       /* posture control torso pitch target, rad */
  double gain_scale[2];   /* joint PD gain scale per leg */
  double posture_w[2];    /* share of the posture torque per leg (stance legs) */
  int clamped;            /* walking: a joint target was clamped to the range this tick */
  int slope_rejected;     /* walking uphill while the library's uphill family is unusable */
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
/* Standing (and the weight shift before walking): both soles under the hips, the torso
 * moved lateral_shift (m) toward the left foot. */
void rtc_stand_targets(const rtc_controller *c, const rtc_measurement *m, double lateral_shift,
                       rtc_targets *t);
/* Walking state, before the targets: step_start = 1 on the first walking tick of a step,
 * when the feet's offsets from the gait's start are taken into c->start_off (to fade over
 * the step); gait_trust every tick. */
void rtc_walk_update(rtc_controller *c, const rtc_measurement *m, const rtc_request *req,
                     int step_start);
/* Walking: the gait at c->gg's phase with the feedback terms. Reads the controller only;
 * t->clamped and t->slope_rejected are for the caller's counters. */
void rtc_walk_targets(const rtc_controller *c, const rtc_measurement *m, const rtc_request *req,
                      rtc_targets *t);
/* Joint Control (28) + Posture Control (29) + gravity compensation + clamp. Returns the
 * number of joints whose torque hit the limit. */
int rtc_torques(const rtc_controller *c, const rtc_measurement *m, const rtc_sensors *s,
                const rtc_targets *t, rtc_output *o);
#endif
