/* Inverse Kinematics (sagittal, analytic) and Lateral Adjust: joint targets from the
 * body / foot targets. */
#include <math.h>

#include "control.h"
#include "slope_internal.h"

/* Targets stay q_target_margin inside the joint range: a guard against a target beyond
 * the joint's reach latching the joint-limit fault (the optimised gaits stay inside it,
 * so on the plateau it does not act). Returns the number of joints clamped. */
int rtc_clamp_targets(const rtc_controller *c, int leg, double q[5], double qd[5]) {
  const rtc_robot_params *rp = c->robot;
  int n = 0;
  for (int k = 0; k < 5; ++k) {
    const double lo = rp->q_min[5 * leg + k] + c->p.q_target_margin;
    const double hi = rp->q_max[5 * leg + k] - c->p.q_target_margin;
    if (q[k] < lo) q[k] = lo, qd[k] = 0, ++n;
    if (q[k] > hi) q[k] = hi, qd[k] = 0, ++n;
  }
  return n;
}

void rtc_leg_ik_at(const rtc_controller *c, int leg, const double R[9], const double p[3],
                   const double v[3], double fp, double q[5], double qd[5]) {
  double s[3], sv[3];
  rtc_mat_tvec(R, p, s);
  rtc_mat_tvec(R, v, sv);
  s[1] -= c->leg.hip_y[leg];
  /* The sole and the ankle lie in the leg plane (no ankle roll), so hip roll is exact. */
  const double r2 = s[1] * s[1] + s[2] * s[2], r = sqrt(r2);
  q[0] = atan2(s[1], -s[2]);
  q[1] = 0;
  const double cf = cos(fp), sf = sin(fp);
  const double ox = c->leg.sole[0] * cf + c->leg.sole[1] * sf;
  const double oz = -c->leg.sole[0] * sf + c->leg.sole[1] * cf;
  const double ankle[2] = {s[0] - ox, -r - oz};
  rtc_leg_ik(&c->leg, ankle, fp, q + 2);
  const double av[2] = {sv[0], r > 1e-6 ? -(s[1] * sv[1] + s[2] * sv[2]) / r : 0};
  qd[0] = r2 > 1e-9 ? (-s[2] * sv[1] + s[1] * sv[2]) / r2 : 0;
  qd[1] = 0;
  rtc_leg_ik_vel(&c->leg, q + 2, av, 0, qd + 2);
}

void rtc_pitch_matrix(double pitch, double R[9]) {
  const double cp = cos(pitch), sp = sin(pitch);
  const double m[9] = {cp, 0, sp, 0, 1, 0, -sp, 0, cp};
  for (int i = 0; i < 9; ++i) R[i] = m[i];
}

void rtc_leg_targets(const rtc_controller *c, const rtc_measurement *m, int leg,
                     const double p[3], const double v[3], double q[5], double qd[5]) {
  double R[9];
  rtc_pitch_matrix(0, R);
  rtc_leg_ik_at(c, leg, R, p, v, rtc_slope_foot_pitch(m), q, qd);
  rtc_clamp_targets(c, leg, q, qd);
}

static void copy_leg(int leg, const double q5[5], const double qd5[5], rtc_targets *t) {
  for (int k = 0; k < 5; ++k) {
    t->q[5 * leg + k] = q5[k];
    t->qd[5 * leg + k] = qd5[k];
  }
}

void rtc_stand_targets(const rtc_controller *c, const rtc_measurement *m, double shift,
                       rtc_targets *t) {
  const double zero[3] = {0, 0, 0};
  for (int l = 0; l < 2; ++l) {
    /* CoM over the sole centres (offset measured at the upright stand pose). */
    double p[3] = {c->com_stand_x - c->p.stand_com_x, c->leg.hip_y[l] - shift,
                   -c->p.stand_height};
    rtc_slope_shear(m, p);
    double q5[5], qd5[5];
    rtc_leg_targets(c, m, l, p, zero, q5, qd5);
    copy_leg(l, q5, qd5, t);
    for (int k = 0; k < 5; ++k) t->tau_gait[5 * l + k] = 0;
    t->gain_scale[l] = 1;
  }
  /* Weight on each foot from where the CoM is between them (lateral). */
  const double dy = m->foot[0][1] - m->foot[1][1];
  double wl = fabs(dy) > 1e-3 ? (m->com[1] - m->foot[1][1]) / dy : 0.5;
  wl = wl < 0 ? 0 : (wl > 1 ? 1 : wl);
  t->support_w[0] = wl;
  t->support_w[1] = 1 - wl;
  t->posture_w[0] = t->posture_w[1] = 0.5;
  t->gait_w = 0;
  t->pitch_ref = 0;
  t->clamped = 0;
  t->slope_rejected = 0;
}
