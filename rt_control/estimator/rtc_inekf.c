/* Contact-aided right-invariant EKF on SE_{2+K}(3) with optional IMU biases.
 * Derivation notes (error convention X_true = Exp(xi) X_est, b_true = b_est + zeta):
 *   d/dt xi_R = -R zeta_g                      - R w_g
 *   d/dt xi_v = [g]x xi_R - [v]x R zeta_g - R zeta_a - [v]x R w_g - R w_a
 *   d/dt xi_p = xi_v     - [p]x R zeta_g       - [p]x R w_g
 *   d/dt xi_d =           - [d]x R zeta_g       - [d]x R w_g + R w_d
 * The group block A_g of A is constant and nilpotent (A_g^3 = 0), so
 * Phi = exp(A dt) is exact for it; the bias columns use B held over the tick.
 * Leg measurement y = R^T (d - p): innovation R y - (d - p) = xi_d - xi_p + R n,
 * so H is constant and the update needs only the d and p columns of P. */
#include "rtc_inekf.h"

#include <math.h>
#include <string.h>

#include "rtc_inekf_math.h"

#define NM RTC_INEKF_NMAX

void rtc_inekf_params_default(rtc_inekf_params *p) {
  memset(p, 0, sizeof(*p));
  p->gyro_noise = 0.005;
  p->accel_noise = 0.05;
  p->gyro_bias_noise = 1e-5;
  p->accel_bias_noise = 1e-4;
  p->contact_noise = 0.02;
  p->fk_cov_floor = 1e-8;
  p->prior_rot = 0.1;
  p->prior_vel = 0.5;
  p->prior_pos = 0.01;
  p->prior_gyro_bias = 0.01;
  p->prior_accel_bias = 0.1;
  p->gravity[2] = -9.81;
  p->dt_min = 1e-5;
  p->dt_max = 0.02;
  p->gyro_max = 34.9;
  p->accel_max = 156.9;
  p->saturation_std = 1.0;
  p->estimate_bias = 1;
}

static int params_valid(const rtc_inekf_params *p) {
  const double pos[] = {p->gyro_noise,      p->accel_noise,     p->contact_noise,
                        p->prior_rot,       p->prior_vel,       p->prior_pos,
                        p->prior_gyro_bias, p->prior_accel_bias, p->dt_min,
                        p->gyro_max,        p->accel_max,       p->saturation_std};
  for (unsigned i = 0; i < sizeof(pos) / sizeof(pos[0]); ++i)
    if (!(pos[i] > 0.0) || !isfinite(pos[i])) return 0;
  const double nonneg[] = {p->gyro_bias_noise, p->accel_bias_noise, p->fk_cov_floor};
  for (unsigned i = 0; i < 3; ++i)
    if (!(nonneg[i] >= 0.0) || !isfinite(nonneg[i])) return 0;
  if (!rtc_inekf_all_finite(p->gravity, 3) || !(p->dt_max >= p->dt_min) || !isfinite(p->dt_max))
    return 0;
  return 1;
}

static void set_diag_block(rtc_inekf *f, int b, double var) {
  for (int a = 0; a < 3; ++a) f->P[3 * b + a][3 * b + a] = var;
}

void rtc_inekf_reset(rtc_inekf *f) {
  const rtc_inekf_params *p = &f->prm;
  memset(f->R, 0, sizeof(f->R));
  for (int i = 0; i < 3; ++i) f->R[i][i] = 1.0;
  memset(f->v, 0, sizeof(f->v));
  memset(f->p, 0, sizeof(f->p));
  memset(f->d, 0, sizeof(f->d));
  memset(f->bg, 0, sizeof(f->bg));
  memset(f->ba, 0, sizeof(f->ba));
  memset(f->P, 0, sizeof(f->P));
  memset(f->foot_active, 0, sizeof(f->foot_active));
  set_diag_block(f, RTC_INEKF_BLK_R, p->prior_rot * p->prior_rot);
  set_diag_block(f, RTC_INEKF_BLK_V, p->prior_vel * p->prior_vel);
  set_diag_block(f, RTC_INEKF_BLK_P, p->prior_pos * p->prior_pos);
  if (p->estimate_bias) {
    set_diag_block(f, RTC_INEKF_BLK_BG, p->prior_gyro_bias * p->prior_gyro_bias);
    set_diag_block(f, RTC_INEKF_BLK_BA, p->prior_accel_bias * p->prior_accel_bias);
  }
  f->faults = 0;
  memset(&f->counts, 0, sizeof(f->counts));
}

int rtc_inekf_init(rtc_inekf *f, const rtc_inekf_params *p) {
  if (!params_valid(p)) return -1;
  f->prm = *p;
  rtc_inekf_reset(f);
  return 0;
}

/* Zero foot i's rows and columns: marginalising a Gaussian drops them. */
static void drop_foot(rtc_inekf *f, int i) {
  const int o = 3 * (RTC_INEKF_BLK_D0 + i);
  for (int r = 0; r < NM; ++r)
    for (int a = 0; a < 3; ++a) f->P[r][o + a] = f->P[o + a][r] = 0.0;
  memset(f->d[i], 0, sizeof(f->d[i]));
  f->foot_active[i] = 0;
}

int rtc_inekf_set_state(rtc_inekf *f, const double R[3][3], const double v[3],
                        const double p[3]) {
  if (!rtc_inekf_all_finite(&R[0][0], 9) || !rtc_inekf_all_finite(v, 3) ||
      !rtc_inekf_all_finite(p, 3))
    return -1;
  memcpy(f->R, R, sizeof(f->R));
  rtc_inekf_so3_normalize(f->R);
  memcpy(f->v, v, sizeof(f->v));
  memcpy(f->p, p, sizeof(f->p));
  for (int i = 0; i < RTC_INEKF_MAX_FEET; ++i) drop_foot(f, i);
  return 0;
}

int rtc_inekf_block_active(const rtc_inekf *f, int b) {
  if (b >= 0 && b <= RTC_INEKF_BLK_P) return 1;
  if (b >= RTC_INEKF_BLK_D0 && b < RTC_INEKF_BLK_D0 + RTC_INEKF_MAX_FEET)
    return f->foot_active[b - RTC_INEKF_BLK_D0] != 0;
  if (b == RTC_INEKF_BLK_BG || b == RTC_INEKF_BLK_BA) return f->prm.estimate_bias != 0;
  return 0;
}

/* Active block indices in increasing order; returns their count. */
static int active_blocks(const rtc_inekf *f, int blk[RTC_INEKF_NBLK]) {
  int n = 0;
  for (int b = 0; b < RTC_INEKF_NBLK; ++b)
    if (rtc_inekf_block_active(f, b)) blk[n++] = b;
  return n;
}

/* Active scalar indices (3 per active block); returns their count. */
static int active_indices(const rtc_inekf *f, int idx[NM]) {
  int blk[RTC_INEKF_NBLK], n = 0;
  const int nb = active_blocks(f, blk);
  for (int k = 0; k < nb; ++k)
    for (int a = 0; a < 3; ++a) idx[n++] = 3 * blk[k] + a;
  return n;
}

int rtc_inekf_dim(const rtc_inekf *f) {
  int blk[RTC_INEKF_NBLK];
  return 3 * active_blocks(f, blk);
}

void rtc_inekf_body_velocity(const rtc_inekf *f, double vb[3]) {
  rtc_inekf_mat3t_vec(f->R, f->v, vb);
}

void rtc_inekf_clear_faults(rtc_inekf *f) { f->faults = 0; }

int rtc_inekf_fk_cov(const double *J, int n, const double *enc_var, double floor_var,
                     double cov[3][3]) {
  if (n < 1 || n > 8 || !rtc_inekf_all_finite(J, 3 * n) || !rtc_inekf_all_finite(enc_var, n) ||
      !isfinite(floor_var))
    return -1;
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) {
      double s = a == b ? floor_var : 0.0;
      for (int k = 0; k < n; ++k) s += J[a * n + k] * enc_var[k] * J[b * n + k];
      cov[a][b] = cov[b][a] = s;
    }
  return 0;
}

/* ---------------------------------------------------------------- propagation */

/* A 3x3 block of the bias coupling F = Phi[group rows, bias columns]. */
typedef struct {
  int r, c; /* block row (group), block column (RTC_INEKF_BLK_BG or _BA) */
  double B[3][3];
} phi_blk;

/* F = (I dt + A_g dt^2/2 + A_g^2 dt^3/6) B from the pre-propagation state,
 * where B holds the bias columns of A. Returns the number of blocks. */
static int build_bias_coupling(const rtc_inekf *f, double dt, phi_blk e[]) {
  double gx[3][3], vx[3][3], px[3][3], gR[3][3], vR[3][3], pR[3][3];
  rtc_inekf_skew(f->prm.gravity, gx);
  rtc_inekf_skew(f->v, vx);
  rtc_inekf_skew(f->p, px);
  rtc_inekf_mat3_mul(gx, f->R, gR);
  rtc_inekf_mat3_mul(vx, f->R, vR);
  rtc_inekf_mat3_mul(px, f->R, pR);
  const double h2 = 0.5 * dt * dt, h3 = dt * dt * dt / 6.0;
  int n = 0;
  phi_blk *rg = &e[n++], *vg = &e[n++], *va = &e[n++], *pg = &e[n++], *pa = &e[n++];
  rg->r = RTC_INEKF_BLK_R; rg->c = RTC_INEKF_BLK_BG;
  vg->r = RTC_INEKF_BLK_V; vg->c = RTC_INEKF_BLK_BG;
  va->r = RTC_INEKF_BLK_V; va->c = RTC_INEKF_BLK_BA;
  pg->r = RTC_INEKF_BLK_P; pg->c = RTC_INEKF_BLK_BG;
  pa->r = RTC_INEKF_BLK_P; pa->c = RTC_INEKF_BLK_BA;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      rg->B[i][j] = -f->R[i][j] * dt;
      vg->B[i][j] = -(vR[i][j] * dt + gR[i][j] * h2);
      va->B[i][j] = -f->R[i][j] * dt;
      pg->B[i][j] = -(pR[i][j] * dt + vR[i][j] * h2 + gR[i][j] * h3);
      pa->B[i][j] = -f->R[i][j] * h2;
    }
  for (int k = 0; k < RTC_INEKF_MAX_FEET; ++k) {
    if (!f->foot_active[k]) continue;
    double dx[3][3], dR[3][3];
    rtc_inekf_skew(f->d[k], dx);
    rtc_inekf_mat3_mul(dx, f->R, dR);
    e[n].r = RTC_INEKF_BLK_D0 + k; e[n].c = RTC_INEKF_BLK_BG;
    for (int i = 0; i < 9; ++i) (&e[n].B[0][0])[i] = -(&dR[0][0])[i] * dt;
    n++;
  }
  return n;
}

/* Lever of a group block in Ad_X: NULL for R (identity), else v, p or d_i. */
static const double *lever(const rtc_inekf *f, int b) {
  if (b == RTC_INEKF_BLK_V) return f->v;
  if (b == RTC_INEKF_BLK_P) return f->p;
  if (b >= RTC_INEKF_BLK_D0 && b < RTC_INEKF_BLK_BG) return f->d[b - RTC_INEKF_BLK_D0];
  return NULL;
}

/* P += Ad_X Q Ad_X^T dt on the group blocks (isotropic noises, so
 * R Q R^T = s^2 I and [a]x W [b]x^T = s_g^2 ((a.b) I - b a^T)), plus bias walks. */
static void add_process_noise(rtc_inekf *f, const int blk[], int nb, double sg2,
                              double sa2, double dt) {
  const double sc2 = f->prm.contact_noise * f->prm.contact_noise;
  for (int x = 0; x < nb; ++x) {
    const int k = blk[x];
    if (k >= RTC_INEKF_BLK_BG) break;
    const double *ck = lever(f, k);
    for (int y = x; y < nb && blk[y] < RTC_INEKF_BLK_BG; ++y) {
      const int l = blk[y];
      const double *cl = lever(f, l);
      double S[3][3];
      if (!ck && !cl) {
        memset(S, 0, sizeof(S));
        for (int a = 0; a < 3; ++a) S[a][a] = sg2;
      } else if (!ck) {
        rtc_inekf_skew(cl, S);
        for (int i = 0; i < 9; ++i) (&S[0][0])[i] *= -sg2;
      } else {
        const double dot = ck[0] * cl[0] + ck[1] * cl[1] + ck[2] * cl[2];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) S[a][b] = sg2 * ((a == b ? dot : 0.0) - cl[a] * ck[b]);
        if (k == l && k == RTC_INEKF_BLK_V)
          for (int a = 0; a < 3; ++a) S[a][a] += sa2;
        if (k == l && k >= RTC_INEKF_BLK_D0)
          for (int a = 0; a < 3; ++a) S[a][a] += sc2;
      }
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          f->P[3 * k + a][3 * l + b] += S[a][b] * dt;
          if (k != l) f->P[3 * l + b][3 * k + a] += S[a][b] * dt;
        }
    }
  }
  if (!f->prm.estimate_bias) return;
  const double qg = f->prm.gyro_bias_noise * f->prm.gyro_bias_noise * dt;
  const double qa = f->prm.accel_bias_noise * f->prm.accel_bias_noise * dt;
  for (int a = 0; a < 3; ++a) {
    f->P[3 * RTC_INEKF_BLK_BG + a][3 * RTC_INEKF_BLK_BG + a] += qg;
    f->P[3 * RTC_INEKF_BLK_BA + a][3 * RTC_INEKF_BLK_BA + a] += qa;
  }
}

/* Rows of block dst += M * rows of block src (all columns; inactive blocks
 * hold zeros, so running over all of them keeps them zero). dst != src. */
static void rows_add(double P[NM][NM], int dst, int src, const double M[3][3]) {
  const double *restrict s0 = P[3 * src], *restrict s1 = P[3 * src + 1],
                         *restrict s2 = P[3 * src + 2];
  for (int a = 0; a < 3; ++a) {
    double *restrict d = P[3 * dst + a];
    const double m0 = M[a][0], m1 = M[a][1], m2 = M[a][2];
    for (int j = 0; j < NM; ++j) d[j] += m0 * s0[j] + m1 * s1[j] + m2 * s2[j];
  }
}

/* Columns of block dst += (columns of block src) * M^T, rows [0, nr). */
static void cols_add(double P[NM][NM], int dst, int src, const double M[3][3], int nr) {
  const int d = 3 * dst, s = 3 * src;
  for (int i = 0; i < nr; ++i) {
    double *row = P[i];
    const double x0 = row[s], x1 = row[s + 1], x2 = row[s + 2];
    for (int a = 0; a < 3; ++a) row[d + a] += M[a][0] * x0 + M[a][1] * x1 + M[a][2] * x2;
  }
}

/* Copy the upper triangle of rows [lo, hi) to the lower: the covariance
 * stays exactly symmetric whatever the rounding. */
static void mirror(double P[NM][NM], int lo, int hi) {
  for (int i = lo; i < hi; ++i)
    for (int j = i + 1; j < NM; ++j) P[j][i] = P[i][j];
}

/* Copy rows [lo, hi) into the matching columns (rows win). */
static void mirror_rows(double P[NM][NM], int lo, int hi) {
  for (int i = lo; i < hi; ++i)
    for (int j = 0; j < NM; ++j) P[j][i] = P[i][j];
}

/* P <- Phi P Phi^T with Phi = [I F; 0 I] [Phi_g 0; 0 I]. Phi_g (group part)
 * is I plus dt[g]x (v<-R), dt^2/2 [g]x (p<-R) and dt I (p<-v). */
static void apply_phi(rtc_inekf *f, double dt, const phi_blk e[], int ne) {
  double (*P)[NM] = f->P;
  double Gv[3][3], Gp[3][3], I3[3][3] = {{dt, 0, 0}, {0, dt, 0}, {0, 0, dt}};
  rtc_inekf_skew(f->prm.gravity, Gv);
  for (int i = 0; i < 9; ++i) {
    (&Gp[0][0])[i] = (&Gv[0][0])[i] * 0.5 * dt * dt;
    (&Gv[0][0])[i] *= dt;
  }
  /* p before v: both read the old v rows/columns. */
  rows_add(P, RTC_INEKF_BLK_P, RTC_INEKF_BLK_R, Gp);
  rows_add(P, RTC_INEKF_BLK_P, RTC_INEKF_BLK_V, I3);
  rows_add(P, RTC_INEKF_BLK_V, RTC_INEKF_BLK_R, Gv);
  cols_add(P, RTC_INEKF_BLK_P, RTC_INEKF_BLK_R, Gp, NM);
  cols_add(P, RTC_INEKF_BLK_P, RTC_INEKF_BLK_V, I3, NM);
  cols_add(P, RTC_INEKF_BLK_V, RTC_INEKF_BLK_R, Gv, NM);
  mirror_rows(P, 3 * RTC_INEKF_BLK_V, 3 * RTC_INEKF_BLK_D0); /* only v, p changed */
  if (ne == 0) return;
  /* Bias coupling. The row pass makes the group rows [P_gg + F P_bg, Y] with
   * Y = P_gb + F P_bb (bias rows are read, never written); the column pass
   * adds Y F^T to P_gg; the mirror copies Y^T into the bias rows. */
  const int g = 3 * RTC_INEKF_BLK_BG;
  for (int q = 0; q < ne; ++q) rows_add(P, e[q].r, e[q].c, e[q].B);
  for (int q = 0; q < ne; ++q) cols_add(P, e[q].r, e[q].c, e[q].B, g);
  mirror(P, 0, g);
}

/* Exact integration for body rate w and specific force a held over dt. */
static void propagate_mean(rtc_inekf *f, const double w[3], const double a[3], double dt) {
  const double phi[3] = {w[0] * dt, w[1] * dt, w[2] * dt};
  double G0[3][3], G1[3][3], G2[3][3], t1[3], t2[3], dv[3], dp[3], Rn[3][3];
  rtc_inekf_so3_gammas(phi, G0, G1, G2);
  rtc_inekf_mat3_vec(G1, a, t1);
  rtc_inekf_mat3_vec(f->R, t1, dv);
  rtc_inekf_mat3_vec(G2, a, t2);
  rtc_inekf_mat3_vec(f->R, t2, dp);
  const double *g = f->prm.gravity;
  for (int i = 0; i < 3; ++i) {
    f->p[i] += f->v[i] * dt + dp[i] * dt * dt + 0.5 * g[i] * dt * dt;
    f->v[i] += dv[i] * dt + g[i] * dt;
  }
  rtc_inekf_mat3_mul(f->R, G0, Rn);
  memcpy(f->R, Rn, sizeof(Rn));
  rtc_inekf_so3_normalize(f->R);
}

/* Clamp each axis to +-lim; returns 1 if any axis was clamped. */
static int clamp3(const double in[3], double lim, double out[3]) {
  int sat = 0;
  for (int i = 0; i < 3; ++i) {
    out[i] = in[i];
    if (out[i] > lim) { out[i] = lim; sat = 1; }
    if (out[i] < -lim) { out[i] = -lim; sat = 1; }
  }
  return sat;
}

uint32_t rtc_inekf_propagate(rtc_inekf *f, const rtc_inekf_imu *imu, double dt) {
  const rtc_inekf_params *pr = &f->prm;
  uint32_t fl = 0;
  if (!rtc_inekf_all_finite(imu->gyro, 3) || !rtc_inekf_all_finite(imu->accel, 3) ||
      !isfinite(dt)) {
    f->counts.nonfinite++;
    f->faults |= RTC_INEKF_FAULT_NONFINITE_IMU;
    return RTC_INEKF_FAULT_NONFINITE_IMU;
  }
  if (dt < pr->dt_min || dt > pr->dt_max) {
    dt = dt < pr->dt_min ? pr->dt_min : pr->dt_max;
    f->counts.dt_clamped++;
    fl |= RTC_INEKF_FAULT_DT_RANGE;
  }
  double w[3], a[3];
  const int sg = clamp3(imu->gyro, pr->gyro_max, w);
  const int sa = clamp3(imu->accel, pr->accel_max, a);
  double sg2 = pr->gyro_noise * pr->gyro_noise, sa2 = pr->accel_noise * pr->accel_noise;
  /* A clamped sample is off by an unknown amount of the order of the range:
   * give that one sample a std of saturation_std * range (density^2 = std^2 dt). */
  const double ks = pr->saturation_std * pr->saturation_std * dt;
  if (sg) sg2 = fmax(sg2, ks * pr->gyro_max * pr->gyro_max);
  if (sa) sa2 = fmax(sa2, ks * pr->accel_max * pr->accel_max);
  if (sg || sa) {
    f->counts.saturated++;
    fl |= RTC_INEKF_FAULT_IMU_SATURATED;
  }
  for (int i = 0; i < 3; ++i) {
    w[i] -= f->bg[i];
    a[i] -= f->ba[i];
  }
  int blk[RTC_INEKF_NBLK];
  phi_blk e[5 + RTC_INEKF_MAX_FEET];
  const int nb = active_blocks(f, blk);
  const int ne = f->prm.estimate_bias ? build_bias_coupling(f, dt, e) : 0;
  add_process_noise(f, blk, nb, sg2, sa2, dt);
  apply_phi(f, dt, e, ne);
  propagate_mean(f, w, a, dt);
  f->counts.ticks++;
  f->faults |= fl;
  return fl;
}

/* ------------------------------------------------------------------ contacts */

/* X <- Exp(delta) X, b <- b + delta_b (delta over all NM entries, zero where
 * inactive). */
static void retract(rtc_inekf *f, const double delta[NM]) {
  double G0[3][3], G1[3][3], Rn[3][3], t[3], u[3];
  rtc_inekf_so3_gammas(&delta[0], G0, G1, NULL);
  double *cols[2 + RTC_INEKF_MAX_FEET] = {f->v, f->p};
  int blk[2 + RTC_INEKF_MAX_FEET] = {RTC_INEKF_BLK_V, RTC_INEKF_BLK_P};
  int nc = 2;
  for (int k = 0; k < RTC_INEKF_MAX_FEET; ++k)
    if (f->foot_active[k]) {
      cols[nc] = f->d[k];
      blk[nc++] = RTC_INEKF_BLK_D0 + k;
    }
  for (int q = 0; q < nc; ++q) { /* column = Exp(phi) column + J_l(phi) rho */
    rtc_inekf_mat3_vec(G0, cols[q], t);
    rtc_inekf_mat3_vec(G1, &delta[3 * blk[q]], u);
    for (int i = 0; i < 3; ++i) cols[q][i] = t[i] + u[i];
  }
  rtc_inekf_mat3_mul(G0, f->R, Rn);
  memcpy(f->R, Rn, sizeof(Rn));
  rtc_inekf_so3_normalize(f->R);
  if (!f->prm.estimate_bias) return;
  for (int i = 0; i < 3; ++i) {
    f->bg[i] += delta[3 * RTC_INEKF_BLK_BG + i];
    f->ba[i] += delta[3 * RTC_INEKF_BLK_BA + i];
  }
}

/* out = R C R^T, C symmetrised and floored. Returns fault bits (0 = usable). */
static uint32_t world_cov(const rtc_inekf *f, const double C[3][3], double out[3][3]) {
  double Cs[3][3], RC[3][3];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) Cs[a][b] = 0.5 * (C[a][b] + C[b][a]);
    if (!(Cs[a][a] >= 0.0)) return RTC_INEKF_FAULT_BAD_FK_COV;
    Cs[a][a] += f->prm.fk_cov_floor;
  }
  rtc_inekf_mat3_mul(f->R, Cs, RC);
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) /* upper triangle, mirrored: exactly symmetric */
      out[a][b] = out[b][a] = RC[a][0] * f->R[b][0] + RC[a][1] * f->R[b][1] + RC[a][2] * f->R[b][2];
  return 0;
}

/* Touchdown: d = p + R fk; xi_d = xi_p - R n, so the new rows copy the p rows
 * and the new diagonal block adds R C R^T. */
static void add_foot(rtc_inekf *f, int k, const double fk[3], const double Nw[3][3]) {
  const int o = 3 * (RTC_INEKF_BLK_D0 + k), p = 3 * RTC_INEKF_BLK_P;
  double t[3];
  rtc_inekf_mat3_vec(f->R, fk, t);
  for (int i = 0; i < 3; ++i) f->d[k][i] = f->p[i] + t[i];
  f->foot_active[k] = 1;
  int idx[NM];
  const int n = active_indices(f, idx);
  for (int x = 0; x < n; ++x)
    for (int a = 0; a < 3; ++a) f->P[o + a][idx[x]] = f->P[p + a][idx[x]];
  for (int x = 0; x < n; ++x)
    for (int a = 0; a < 3; ++a) f->P[idx[x]][o + a] = f->P[o + a][idx[x]];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) f->P[o + a][o + b] = f->P[p + a][p + b] + Nw[a][b];
  f->counts.touchdowns++;
}

/* Kalman update with feet ft[0..m-1]: z_q = R fk_q - (d_q - p), H = [-I at p,
 * I at d_q]. With S = L L^T and W = L^{-1} H P (rows = measurement
 * components, columns = all NM states; inactive columns are zero):
 * delta = W^T L^{-1} z and P <- P - W^T W, exactly symmetric by mirroring. */
static uint32_t correct(rtc_inekf *f, const int ft[], int m, const double fk[][3],
                        const double Nw[][3][3]) {
  double (*P)[NM] = f->P, (*W)[NM] = f->U;
  const int nz = 3 * m, p = 3 * RTC_INEKF_BLK_P;
  double S[6][6], z[6], delta[NM];
  for (int q = 0; q < m; ++q) {
    const int o = 3 * (RTC_INEKF_BLK_D0 + ft[q]);
    double t[3];
    rtc_inekf_mat3_vec(f->R, fk[q], t);
    for (int a = 0; a < 3; ++a) {
      z[3 * q + a] = t[a] - (f->d[ft[q]][a] - f->p[a]);
      for (int j = 0; j < NM; ++j) W[3 * q + a][j] = P[o + a][j] - P[p + a][j]; /* H P */
    }
  }
  for (int q = 0; q < m; ++q) { /* S = H P H^T + N */
    const int o = 3 * (RTC_INEKF_BLK_D0 + ft[q]);
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < nz; ++c)
        S[3 * q + a][c] = W[c][o + a] - W[c][p + a] + (c / 3 == q ? Nw[q][a][c % 3] : 0.0);
  }
  if (rtc_inekf_chol(&S[0][0], nz, 6) != 0) return RTC_INEKF_FAULT_UPDATE_REJECTED;
  for (int i = 0; i < nz; ++i) { /* W <- L^{-1} W, row by row */
    for (int k = 0; k < i; ++k)
      for (int j = 0; j < NM; ++j) W[i][j] -= S[i][k] * W[k][j];
    const double inv = 1.0 / S[i][i];
    for (int j = 0; j < NM; ++j) W[i][j] *= inv;
  }
  rtc_inekf_chol_fwd(&S[0][0], nz, 6, z);
  for (int j = 0; j < NM; ++j) { /* the new diagonal must stay positive */
    double dsq = 0.0;
    for (int c = 0; c < nz; ++c) dsq += W[c][j] * W[c][j];
    if (P[j][j] > 0.0 && !(P[j][j] - dsq > 0.0)) return RTC_INEKF_FAULT_UPDATE_REJECTED;
  }
  for (int j = 0; j < NM; ++j) delta[j] = 0.0;
  for (int c = 0; c < nz; ++c)
    for (int j = 0; j < NM; ++j) delta[j] += W[c][j] * z[c];
  /* Both triangles: (i,j) and (j,i) see the same products in the same
   * order, so P stays exactly symmetric without a mirror pass. */
  for (int c = 0; c < nz; ++c)
    for (int i = 0; i < NM; ++i) {
      const double wi = W[c][i];
      for (int j = 0; j < NM; ++j) P[i][j] -= wi * W[c][j];
    }
  if (!rtc_inekf_all_finite(delta, NM)) return RTC_INEKF_FAULT_UPDATE_REJECTED;
  retract(f, delta);
  return 0;
}

/* Foot k's measurement usable? Fills Nw on success; else returns fault bits. */
static uint32_t check_foot(const rtc_inekf *f, const double fk[3], const double C[3][3],
                           double Nw[3][3]) {
  if (!rtc_inekf_all_finite(fk, 3) || !rtc_inekf_all_finite(&C[0][0], 9))
    return RTC_INEKF_FAULT_NONFINITE_FK;
  return world_cov(f, C, Nw);
}

uint32_t rtc_inekf_contacts(rtc_inekf *f, const int contact[RTC_INEKF_MAX_FEET],
                            const double fk_pos[RTC_INEKF_MAX_FEET][3],
                            const double fk_cov[RTC_INEKF_MAX_FEET][3][3]) {
  uint32_t fl = 0;
  int ft[RTC_INEKF_MAX_FEET], m = 0;
  double fk[RTC_INEKF_MAX_FEET][3], Nw[RTC_INEKF_MAX_FEET][3][3];
  for (int k = 0; k < RTC_INEKF_MAX_FEET; ++k) {
    if (!contact[k]) {
      if (f->foot_active[k]) {
        drop_foot(f, k);
        f->counts.liftoffs++;
      }
      continue;
    }
    const uint32_t bad = check_foot(f, fk_pos[k], fk_cov[k], Nw[m]);
    if (bad) { /* keep the foot's state as it is; no information this tick */
      f->counts.bad_fk++;
      fl |= bad;
      continue;
    }
    if (!f->foot_active[k]) {
      add_foot(f, k, fk_pos[k], Nw[m]);
      continue; /* its first measurement is its initial value */
    }
    memcpy(fk[m], fk_pos[k], sizeof(fk[m]));
    ft[m++] = k;
  }
  if (m > 0) {
    const uint32_t u = correct(f, ft, m, fk, Nw);
    if (u) f->counts.update_rejected++;
    fl |= u;
  }
  f->faults |= fl;
  return fl;
}

uint32_t rtc_inekf_step(rtc_inekf *f, const rtc_inekf_imu *imu,
                        const int contact[RTC_INEKF_MAX_FEET],
                        const double fk_pos[RTC_INEKF_MAX_FEET][3],
                        const double fk_cov[RTC_INEKF_MAX_FEET][3][3], double dt) {
  const uint32_t fl = rtc_inekf_propagate(f, imu, dt);
  if (fl & RTC_INEKF_FAULT_NONFINITE_IMU) return fl; /* hold the estimate */
  return fl | rtc_inekf_contacts(f, contact, fk_pos, fk_cov);
}
