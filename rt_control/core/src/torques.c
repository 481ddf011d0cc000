/* Joint Control (28), Posture Control (29), gravity compensation, output clamp. */
#include <math.h>

#include "control.h"

/* tau_G: the tree's joint gravity torques, minus what the legs must push to carry the
 * body: each foot carries support_w * m g at its sole. */
static void gravity_comp(const rtc_controller *c, const rtc_measurement *m,
                         const double support_w[2], double tg[RTC_NJ]) {
  const rtc_robot_params *rp = c->robot;
  rtc_tree_gravity(rp, &m->tree, tg);
  for (int l = 0; l < 2; ++l) {
    if (!(support_w[l] > 0)) continue;
    const double f[3] = {0, 0, -support_w[l] * rp->total_mass * rp->gravity};
    rtc_tree_add_point_force(rp, &m->tree, rp->sole[l].body, m->foot[l], f, tg);
  }
}

/* Posture Control, eq. (29), with Psi_d = (0, gait pitch, yaw_ref): applied at the stance hip's
 * roll, pitch and yaw joints. The joint torque acts on the torso with the opposite sign,
 * so +K * error at the joint turns the torso back. */
static void posture(const rtc_controller *c, const rtc_measurement *m, const rtc_targets *t,
                    double tp[RTC_NJ]) {
  const double e[3] = {m->rpy[0], m->rpy[1] - t->pitch_ref,
                       atan2(sin(m->rpy[2] - c->yaw_ref), cos(m->rpy[2] - c->yaw_ref))};
  static const int joint_of_axis[3] = {0, 2, 1}; /* roll, pitch, yaw -> leg joint */
  for (int j = 0; j < RTC_NJ; ++j) tp[j] = 0;
  for (int l = 0; l < 2; ++l)
    for (int a = 0; a < 3; ++a)
      tp[5 * l + joint_of_axis[a]] +=
          t->posture_w[l] * (c->p.kp_att[a] * e[a] + c->p.kd_att[a] * m->rpy_rate[a]);
}

int rtc_torques(const rtc_controller *c, const rtc_measurement *m, const rtc_sensors *s,
                const rtc_targets *t, rtc_output *o) {
  const rtc_robot_params *rp = c->robot;
  const double lim = rp->tau_max;
  double tg[RTC_NJ], tp[RTC_NJ];
  gravity_comp(c, m, t->support_w, tg);
  posture(c, m, t, tp);
  int sat = 0;
  for (int j = 0; j < RTC_NJ; ++j) {
    const int k = j % 5, leg = j / 5;
    const double g = t->gain_scale[leg];
    const double tq = g * c->p.kp[k] * (t->q[j] - s->q[j]) + g * c->p.kd[k] * (t->qd[j] - s->qd[j]);
    double tau = tq + tp[j] + (1 - t->gait_w) * tg[j] + t->gait_w * t->tau_gait[j];
    if (tau > lim) tau = lim, ++sat;
    if (tau < -lim) tau = -lim, ++sat;
    if (!isfinite(tau)) tau = 0;
    o->tau_ff[j] = tau;
    /* kp = kd = 0, so q_des and qd_des only inform the drive; they are kept within the
     * joint's range and speed limit so that a target the IK sends far off (a fall, a
     * straight knee) never makes the command itself implausible to the receiver. */
    o->q_des[j] = isfinite(t->q[j]) ? fmin(fmax(t->q[j], rp->q_min[j]), rp->q_max[j]) : s->q[j];
    o->qd_des[j] = isfinite(t->qd[j]) ? fmin(fmax(t->qd[j], -rp->qd_max), rp->qd_max) : 0;
    o->kp[j] = 0;
    o->kd[j] = 0;
  }
  return sat;
}
