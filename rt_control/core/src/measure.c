/* Per-tick measurements the blocks share: attitude, kinematics in the heading frame,
 * contact, filtered velocity. The heading frame is the world turned by the torso yaw,
 * with its origin at the torso frame origin (the hip centre). */
#include <math.h>

#include "measure.h"
#include "slope_internal.h"

static void torso_attitude(const rtc_controller *c, const rtc_sensors *s, rtc_measurement *m) {
  const rtc_robot_params *rp = c->robot;
  double Rwi[9], Rs[9], Rwt[9], w[3];
  rtc_quat_to_mat(s->imu_quat, Rwi);
  rtc_quat_to_mat(rp->imu.quat, Rs);
  for (int i = 0; i < 3; ++i) /* Rwt = Rwi * Rs^T */
    for (int j = 0; j < 3; ++j)
      Rwt[3 * i + j] = Rwi[3 * i] * Rs[3 * j] + Rwi[3 * i + 1] * Rs[3 * j + 1] + Rwi[3 * i + 2] * Rs[3 * j + 2];
  rtc_mat_to_rpy(Rwt, m->rpy);
  rtc_mat_vec(Rs, s->imu_gyro, w); /* body rates in the torso frame */
  const double sr = sin(m->rpy[0]), cr = cos(m->rpy[0]), cp = cos(m->rpy[1]), tp = tan(m->rpy[1]);
  m->rpy_rate[0] = w[0] + sr * tp * w[1] + cr * tp * w[2];
  m->rpy_rate[1] = cr * w[1] - sr * w[2];
  m->rpy_rate[2] = (sr * w[1] + cr * w[2]) / (fabs(cp) > 1e-3 ? cp : 1e-3);
  m->tilt = acos(Rwt[8] > 1 ? 1 : (Rwt[8] < -1 ? -1 : Rwt[8]));
}

static void heading_kinematics(const rtc_controller *c, const rtc_sensors *s,
                               rtc_measurement *m) {
  const rtc_robot_params *rp = c->robot;
  const double hr = 0.5 * m->rpy[0], hp = 0.5 * m->rpy[1];
  const double quat[4] = {cos(hp) * cos(hr), cos(hp) * sin(hr), sin(hp) * cos(hr),
                          -sin(hp) * sin(hr)}; /* qy(pitch) * qx(roll) */
  const double zero[3] = {0, 0, 0};
  rtc_tree_fk(rp, zero, quat, s->q, &m->tree);
  rtc_tree_site_pos(&m->tree, &rp->sole[0], m->foot[0]);
  rtc_tree_site_pos(&m->tree, &rp->sole[1], m->foot[1]);
  rtc_tree_com(rp, &m->tree, m->com);
}

static void velocity(rtc_controller *c, const rtc_sensors *s, rtc_measurement *m) {
  const double cy = cos(m->rpy[2]), sy = sin(m->rpy[2]);
  const double vh[3] = {cy * s->v_world[0] + sy * s->v_world[1],
                        -sy * s->v_world[0] + cy * s->v_world[1], s->v_world[2]};
  const double a = c->p.dt / (c->p.v_filter_tc + c->p.dt);
  for (int i = 0; i < 3; ++i) {
    m->v_now[i] = vh[i];
    c->v_filt[i] += a * (vh[i] - c->v_filt[i]);
    m->v_filt[i] = c->v_filt[i];
  }
}

void rtc_measure(rtc_controller *c, const rtc_sensors *s, rtc_measurement *m) {
  torso_attitude(c, s, m);
  heading_kinematics(c, s, m);
  velocity(c, s, m);
  for (int l = 0; l < 2; ++l) {
    m->fz[l] = -s->ankle_force[l][2]; /* force on the foot from the shank: -z is load */
    /* Touchdown for the gait clock: a plain threshold, so the step ends on the first tick
     * the swing foot carries load. The estimator has its own detector (rtc_inekf_contact,
     * set in rtc_velest.c: 100 N on, 60 N off, 5-tick debounce) for another question: is
     * the foot loaded firmly enough to be a fixed point for the filter? Debouncing here
     * would delay every stance switch by 5 ms; a foot at 40 N still slides. */
    m->contact[l] = m->fz[l] > c->p.fz_touchdown;
  }
  rtc_slope_update(c, m, s);
  m->slope = c->slope.est;
  m->slope_tan = c->slope.tan;
}
