/* Kinematic tree (MuJoCo conventions) and analytic sagittal leg IK. */
#include "rtc/kin.h"

#include <math.h>

void rtc_quat_to_mat(const double q[4], double R[9]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  double n = w * w + x * x + y * y + z * z;
  double s = n > 0 ? 2.0 / n : 0.0;
  R[0] = 1 - s * (y * y + z * z); R[1] = s * (x * y - w * z);     R[2] = s * (x * z + w * y);
  R[3] = s * (x * y + w * z);     R[4] = 1 - s * (x * x + z * z); R[5] = s * (y * z - w * x);
  R[6] = s * (x * z - w * y);     R[7] = s * (y * z + w * x);     R[8] = 1 - s * (x * x + y * y);
}

void rtc_mat_vec(const double R[9], const double v[3], double o[3]) {
  for (int i = 0; i < 3; ++i) o[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

void rtc_mat_tvec(const double R[9], const double v[3], double o[3]) {
  for (int i = 0; i < 3; ++i) o[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
}

static void mat_mul(const double A[9], const double B[9], double C[9]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
}

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

void rtc_mat_to_rpy(const double R[9], double rpy[3]) {
  double sp = -R[6];
  sp = sp > 1 ? 1 : (sp < -1 ? -1 : sp);
  rpy[0] = atan2(R[7], R[8]);
  rpy[1] = asin(sp);
  rpy[2] = atan2(R[3], R[0]);
}

/* Rotation by angle a about the unit axis u (Rodrigues). */
static void axis_angle(const double u[3], double a, double R[9]) {
  double c = cos(a), s = sin(a), t = 1 - c;
  R[0] = t * u[0] * u[0] + c;        R[1] = t * u[0] * u[1] - s * u[2]; R[2] = t * u[0] * u[2] + s * u[1];
  R[3] = t * u[0] * u[1] + s * u[2]; R[4] = t * u[1] * u[1] + c;        R[5] = t * u[1] * u[2] - s * u[0];
  R[6] = t * u[0] * u[2] - s * u[1]; R[7] = t * u[1] * u[2] + s * u[0]; R[8] = t * u[2] * u[2] + c;
}

static void fk_body(const rtc_robot_params *rp, const double q[RTC_NJ], int b, rtc_tree_state *ts) {
  const rtc_body_params *bp = &rp->body[b];
  const int pa = bp->parent;
  double Rl[9], t[3];
  rtc_quat_to_mat(bp->quat, Rl);
  mat_mul(ts->R[pa], Rl, ts->R[b]);
  rtc_mat_vec(ts->R[pa], bp->pos, t);
  for (int i = 0; i < 3; ++i) ts->p[b][i] = ts->p[pa][i] + t[i];
  if (bp->joint < 0) return;
  double Rj[9], Rb[9], a[3], off[3];
  rtc_mat_vec(ts->R[b], bp->jnt_axis, ts->axis[b]);
  rtc_mat_vec(ts->R[b], bp->jnt_pos, a);
  for (int i = 0; i < 3; ++i) ts->anchor[b][i] = ts->p[b][i] + a[i];
  axis_angle(bp->jnt_axis, q[bp->joint], Rj);
  mat_mul(ts->R[b], Rj, Rb);
  for (int i = 0; i < 9; ++i) ts->R[b][i] = Rb[i];
  rtc_mat_vec(ts->R[b], bp->jnt_pos, off);
  for (int i = 0; i < 3; ++i) ts->p[b][i] = ts->anchor[b][i] - off[i];
}

void rtc_tree_fk(const rtc_robot_params *rp, const double base_pos[3], const double base_quat[4],
                 const double q[RTC_NJ], rtc_tree_state *ts) {
  rtc_quat_to_mat(base_quat, ts->R[0]);
  for (int i = 0; i < 3; ++i) {
    ts->p[0][i] = base_pos[i];
    ts->axis[0][i] = 0;
    ts->anchor[0][i] = base_pos[i];
  }
  for (int b = 1; b < RTC_NBODY; ++b) fk_body(rp, q, b, ts);
  for (int b = 0; b < RTC_NBODY; ++b) {
    double c[3];
    rtc_mat_vec(ts->R[b], rp->body[b].com, c);
    for (int i = 0; i < 3; ++i) ts->com[b][i] = ts->p[b][i] + c[i];
  }
}

void rtc_tree_site_pos(const rtc_tree_state *ts, const rtc_site_params *s, double pos[3]) {
  double t[3];
  rtc_mat_vec(ts->R[s->body], s->pos, t);
  for (int i = 0; i < 3; ++i) pos[i] = ts->p[s->body][i] + t[i];
}

void rtc_tree_com(const rtc_robot_params *rp, const rtc_tree_state *ts, double com[3]) {
  double m = 0, c[3] = {0, 0, 0};
  for (int b = 0; b < RTC_NBODY; ++b) {
    m += rp->body[b].mass;
    for (int i = 0; i < 3; ++i) c[i] += rp->body[b].mass * ts->com[b][i];
  }
  for (int i = 0; i < 3; ++i) com[i] = m > 0 ? c[i] / m : 0;
}

void rtc_tree_gravity(const rtc_robot_params *rp, const rtc_tree_state *ts, double tau[RTC_NJ]) {
  /* Subtree mass and first mass moment, accumulated leaves to root (parent < child). */
  double msub[RTC_NBODY], mc[RTC_NBODY][3];
  for (int b = 0; b < RTC_NBODY; ++b) {
    msub[b] = rp->body[b].mass;
    for (int i = 0; i < 3; ++i) mc[b][i] = rp->body[b].mass * ts->com[b][i];
  }
  for (int b = RTC_NBODY - 1; b > 0; --b) {
    int pa = rp->body[b].parent;
    msub[pa] += msub[b];
    for (int i = 0; i < 3; ++i) mc[pa][i] += mc[b][i];
  }
  const double g[3] = {0, 0, -rp->gravity};
  for (int j = 0; j < RTC_NJ; ++j) tau[j] = 0;
  for (int b = 1; b < RTC_NBODY; ++b) {
    if (rp->body[b].joint < 0) continue;
    double r[3], f[3], m[3];
    for (int i = 0; i < 3; ++i) {
      r[i] = mc[b][i] - msub[b] * ts->anchor[b][i];
      f[i] = g[i];
    }
    cross(r, f, m); /* moment of the subtree's weight about the anchor */
    tau[rp->body[b].joint] = -(m[0] * ts->axis[b][0] + m[1] * ts->axis[b][1] + m[2] * ts->axis[b][2]);
  }
}

void rtc_tree_add_point_force(const rtc_robot_params *rp, const rtc_tree_state *ts, int body,
                              const double point[3], const double f[3], double tau[RTC_NJ]) {
  for (int b = body; b > 0; b = rp->body[b].parent) {
    if (rp->body[b].joint < 0) continue;
    double r[3], axr[3];
    for (int i = 0; i < 3; ++i) r[i] = point[i] - ts->anchor[b][i];
    cross(ts->axis[b], r, axr);
    tau[rp->body[b].joint] += axr[0] * f[0] + axr[1] * f[1] + axr[2] * f[2];
  }
}

void rtc_leg_geom_from_robot(const rtc_robot_params *rp, rtc_leg_geom *g) {
  /* Left leg bodies: hip roll, hip yaw, thigh, shank, foot = joint_body[0..4]. */
  const double *k = rp->body[rp->joint_body[3]].pos, *a = rp->body[rp->joint_body[4]].pos;
  g->l_thigh = sqrt(k[0] * k[0] + k[2] * k[2]);
  g->l_shank = sqrt(a[0] * a[0] + a[2] * a[2]);
  g->sole[0] = rp->sole[0].pos[0];
  g->sole[1] = rp->sole[0].pos[2];
  g->hip_y[0] = rp->body[rp->joint_body[0]].pos[1];
  g->hip_y[1] = rp->body[rp->joint_body[5]].pos[1];
}

void rtc_leg_fk(const rtc_leg_geom *g, const double q[3], double ankle[2], double *foot_pitch) {
  ankle[0] = -g->l_thigh * sin(q[0]) - g->l_shank * sin(q[0] + q[1]);
  ankle[1] = -g->l_thigh * cos(q[0]) - g->l_shank * cos(q[0] + q[1]);
  *foot_pitch = q[0] + q[1] + q[2];
}

int rtc_leg_ik(const rtc_leg_geom *g, const double ankle[2], double foot_pitch, double q[3]) {
  const double l1 = g->l_thigh, l2 = g->l_shank;
  double d2 = ankle[0] * ankle[0] + ankle[1] * ankle[1];
  double c = (d2 - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  int clipped = 0;
  /* Keep a little knee bend: the straight knee is a singularity. */
  const double cmax = cos(0.02), cmin = cos(2.4);
  if (!(c <= cmax)) { c = cmax; clipped = 1; }
  if (!(c >= cmin)) { c = cmin; clipped = 1; }
  q[1] = acos(c);
  double beta = atan2(l2 * sin(q[1]), l1 + l2 * c);
  q[0] = atan2(-ankle[0], -ankle[1]) - beta;
  q[2] = foot_pitch - q[0] - q[1];
  return clipped;
}

int rtc_leg_ik_vel(const rtc_leg_geom *g, const double q[3], const double v[2],
                   double foot_pitch_rate, double qd[3]) {
  double a[2], fp;
  rtc_leg_fk(g, q, a, &fp);
  /* d(ankle)/d(q0, q1): columns [z, -l2 cos(q0+q1)], [-x, l2 sin(q0+q1)]. */
  double j00 = a[1], j01 = -g->l_shank * cos(q[0] + q[1]);
  double j10 = -a[0], j11 = g->l_shank * sin(q[0] + q[1]);
  double det = j00 * j11 - j01 * j10;
  if (fabs(det) < 1e-6) {
    qd[0] = qd[1] = qd[2] = 0;
    return 1;
  }
  qd[0] = (j11 * v[0] - j01 * v[1]) / det;
  qd[1] = (-j10 * v[0] + j00 * v[1]) / det;
  qd[2] = foot_pitch_rate - qd[0] - qd[1];
  return 0;
}
