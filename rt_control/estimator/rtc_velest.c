#include "rtc_velest.h"

#include <math.h>

void rtc_velest_params_default(rtc_velest_params *p) {
  rtc_inekf_params_default(&p->ekf);
  rtc_inekf_contact_params_default(&p->contact);
  rtc_inekf_kinvel_params_default(&p->baseline);
  /* Chosen on replays of MuJoCo runs (docs/benchmarks.md, ## Estimator, "Parameter
   * choice"). The sole site is not a fixed point: the foot slides for a few ms after it
   * lands and rolls onto its toe before lift-off. So the leg measurement gets a 1.7 cm
   * std (not the encoders' ~0.1 mm), the foot slip noise is halved, and a foot counts as
   * in contact from 100 N to 60 N held for 5 ticks (standing load here: 133 N per foot).
   * Together they cut the walking error 3x against the library defaults. The controller's
   * touchdown test (measure.c, fz_touchdown 40 N, no debounce) is kept apart on purpose: it
   * must end a step on the first loaded tick, where this one must wait until the foot holds. */
  p->fk_var = 3e-4;
  p->ekf.contact_noise = 0.01;
  p->contact.f_on = 100.0;
  p->contact.f_off = 60.0;
  p->contact.debounce = 5;
}

int rtc_velest_init_with(rtc_velest *e, const rtc_robot_params *robot, const rtc_velest_params *p) {
  if (!robot || !(p->fk_var > 0.0) || !isfinite(p->fk_var)) return -1;
  e->robot = robot;
  e->started = 0;
  e->last_us = 0;
  e->faults = 0;
  e->fk_var = p->fk_var;
  e->v_baseline[0] = e->v_baseline[1] = e->v_baseline[2] = 0;
  e->contact[0] = e->contact[1] = 0;
  if (rtc_inekf_contact_init(&e->det, &p->contact) != 0) return -1;
  if (rtc_inekf_kinvel_init(&e->base, &p->baseline) != 0) return -1;
  return rtc_inekf_init(&e->f, &p->ekf);
}

int rtc_velest_init(rtc_velest *e, const rtc_robot_params *robot) {
  rtc_velest_params p;
  rtc_velest_params_default(&p);
  return rtc_velest_init_with(e, robot, &p);
}

static int finite_all(const double *v, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

/* IMU frame from the torso frame: p_imu = Rs^T (p_torso - r). */
static void torso_to_imu(const rtc_site_params *imu, const double pt[3], double out[3]) {
  double Rs[9], d[3] = {pt[0] - imu->pos[0], pt[1] - imu->pos[1], pt[2] - imu->pos[2]};
  rtc_quat_to_mat(imu->quat, Rs);
  rtc_mat_tvec(Rs, d, out);
}

/* Velocity of the sole site relative to the torso from joint motion, J qd, in the frame
 * of the tree (built at the torso with identity pose): sum over the hinges of the sole's
 * chain of axis x (sole - anchor) qd. */
static void sole_velocity(const rtc_robot_params *rp, const rtc_tree_state *ts, int leg,
                          const double pt[3], const double qd[RTC_NJ], double out[3]) {
  out[0] = out[1] = out[2] = 0;
  for (int b = rp->sole[leg].body; b > 0; b = rp->body[b].parent) {
    const int j = rp->body[b].joint;
    if (j < 0) continue;
    const double *a = ts->axis[b];
    const double r[3] = {pt[0] - ts->anchor[b][0], pt[1] - ts->anchor[b][1],
                         pt[2] - ts->anchor[b][2]};
    out[0] += (a[1] * r[2] - a[2] * r[1]) * qd[j];
    out[1] += (a[2] * r[0] - a[0] * r[2]) * qd[j];
    out[2] += (a[0] * r[1] - a[1] * r[0]) * qd[j];
  }
}

/* Torso CoM velocity from the IMU's: v_imu + R (w x r), r = the torso CoM in the IMU frame. */
static void imu_to_com(const double R[3][3], const double w[3], const double v_imu[3],
                       const double r[3], double out[3]) {
  const double wr[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                        w[0] * r[1] - w[1] * r[0]};
  for (int i = 0; i < 3; ++i) out[i] = v_imu[i] + R[i][0] * wr[0] + R[i][1] * wr[1] + R[i][2] * wr[2];
}

static void start(rtc_velest *e, const rtc_sensors *s) {
  double Rm[9], R[3][3], z[3] = {0, 0, 0};
  rtc_quat_to_mat(s->imu_quat, Rm);
  for (int i = 0; i < 9; ++i) R[i / 3][i % 3] = Rm[i];
  rtc_inekf_set_state(&e->f, R, z, z);
  e->started = 1;
}

int rtc_velest_step(rtc_velest *e, const rtc_sensors *s, int64_t t_us, double v_world[3]) {
  if (!finite_all(s->q, RTC_NJ) || !finite_all(s->imu_quat, 4) || !finite_all(s->imu_gyro, 3) ||
      !finite_all(s->imu_accel, 3) || !finite_all(&s->ankle_force[0][0], 6)) {
    v_world[0] = v_world[1] = v_world[2] = NAN;
    return -1;
  }
  if (!e->started) start(e, s);
  const rtc_robot_params *rp = e->robot;
  const double zero[3] = {0, 0, 0}, unit[4] = {1, 0, 0, 0};
  rtc_tree_fk(rp, zero, unit, s->q, &e->tree);
  double fk[RTC_INEKF_MAX_FEET][3], cov[RTC_INEKF_MAX_FEET][3][3] = {{{0}}};
  double fkv[RTC_INEKF_MAX_FEET][3];
  int *contact = e->contact;
  const double fz[RTC_INEKF_MAX_FEET] = {-s->ankle_force[0][2], -s->ankle_force[1][2]};
  rtc_inekf_contact_step(&e->det, fz, contact);
  double Rs[9];
  rtc_quat_to_mat(rp->imu.quat, Rs);
  for (int l = 0; l < 2; ++l) {
    double pt[3], vt[3];
    rtc_tree_site_pos(&e->tree, &rp->sole[l], pt);
    torso_to_imu(&rp->imu, pt, fk[l]);
    sole_velocity(rp, &e->tree, l, pt, s->qd, vt);
    rtc_mat_tvec(Rs, vt, fkv[l]); /* a velocity: rotation only */
    for (int i = 0; i < 3; ++i) cov[l][i][i] = e->fk_var; /* encoder + link-length error */
  }
  rtc_inekf_imu imu;
  for (int i = 0; i < 3; ++i) imu.gyro[i] = s->imu_gyro[i], imu.accel[i] = s->imu_accel[i];
  const double dt = e->last_us ? 1e-6 * (double)(t_us - e->last_us) : 0.001;
  e->last_us = t_us;
  e->faults |= rtc_inekf_step(&e->f, &imu, contact, fk, cov, dt);
  double r[3], w[3], Rimu[3][3], Rm[9];
  torso_to_imu(&rp->imu, rp->body[0].com, r);
  for (int i = 0; i < 3; ++i) w[i] = s->imu_gyro[i] - e->f.bg[i];
  imu_to_com(e->f.R, w, e->f.v, r, v_world);
  /* Baseline: its own orientation (the IMU's quaternion output) and the raw gyro, so it
   * shares nothing with the EKF but the contact flags. */
  rtc_quat_to_mat(s->imu_quat, Rm);
  for (int i = 0; i < 9; ++i) Rimu[i / 3][i % 3] = Rm[i];
  if (rtc_inekf_kinvel_step(&e->base, Rimu, s->imu_gyro, contact, fk, fkv, dt > 0 ? dt : 0.001) == 0 &&
      e->base.valid)
    imu_to_com(Rimu, s->imu_gyro, e->base.v, r, e->v_baseline);
  return 0;
}
