#include "rtcd_velest.h"

#include <math.h>

int rtcd_velest_init(rtcd_velest *e) {
  rtc_inekf_params p;
  rtc_inekf_params_default(&p);
  e->started = 0;
  e->last_us = 0;
  e->faults = 0;
  e->fk_var = 1e-6;
  rtc_inekf_contact_params cp;
  rtc_inekf_contact_params_default(&cp);
  if (rtc_inekf_contact_init(&e->det, &cp) != 0) return -1;
  return rtc_inekf_init(&e->f, &p);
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

static void start(rtcd_velest *e, const rtc_sensors *s) {
  double Rm[9], R[3][3], z[3] = {0, 0, 0};
  rtc_quat_to_mat(s->imu_quat, Rm);
  for (int i = 0; i < 9; ++i) R[i / 3][i % 3] = Rm[i];
  rtc_inekf_set_state(&e->f, R, z, z);
  e->started = 1;
}

int rtcd_velest_step(rtcd_velest *e, const rtc_sensors *s, double v_world[3]) {
  if (!finite_all(s->q, RTC_NJ) || !finite_all(s->imu_quat, 4) || !finite_all(s->imu_gyro, 3) ||
      !finite_all(s->imu_accel, 3) || !finite_all(&s->ankle_force[0][0], 6)) {
    v_world[0] = v_world[1] = v_world[2] = NAN;
    return -1;
  }
  if (!e->started) start(e, s);
  const rtc_robot_params *rp = rtc_robot();
  const double zero[3] = {0, 0, 0}, unit[4] = {1, 0, 0, 0};
  rtc_tree_fk(rp, zero, unit, s->q, &e->tree);
  double fk[RTC_INEKF_MAX_FEET][3], cov[RTC_INEKF_MAX_FEET][3][3] = {{{0}}};
  int contact[RTC_INEKF_MAX_FEET];
  const double fz[RTC_INEKF_MAX_FEET] = {-s->ankle_force[0][2], -s->ankle_force[1][2]};
  rtc_inekf_contact_step(&e->det, fz, contact);
  for (int l = 0; l < 2; ++l) {
    double pt[3];
    rtc_tree_site_pos(&e->tree, &rp->sole[l], pt);
    torso_to_imu(&rp->imu, pt, fk[l]);
    for (int i = 0; i < 3; ++i) cov[l][i][i] = e->fk_var; /* encoder + link-length error */
  }
  rtc_inekf_imu imu;
  for (int i = 0; i < 3; ++i) imu.gyro[i] = s->imu_gyro[i], imu.accel[i] = s->imu_accel[i];
  const double dt = e->last_us ? 1e-6 * (double)(s->t_us - e->last_us) : 0.001;
  e->last_us = s->t_us;
  e->faults |= rtc_inekf_step(&e->f, &imu, contact, fk, cov, dt);
  /* Torso CoM velocity: v_imu + R (w x r), r = the torso's CoM in the IMU frame. */
  double r[3], w[3], wr[3];
  torso_to_imu(&rp->imu, rp->body[0].com, r);
  for (int i = 0; i < 3; ++i) w[i] = s->imu_gyro[i] - e->f.bg[i];
  wr[0] = w[1] * r[2] - w[2] * r[1];
  wr[1] = w[2] * r[0] - w[0] * r[2];
  wr[2] = w[0] * r[1] - w[1] * r[0];
  for (int i = 0; i < 3; ++i)
    v_world[i] = e->f.v[i] + e->f.R[i][0] * wr[0] + e->f.R[i][1] * wr[1] + e->f.R[i][2] * wr[2];
  return 0;
}
