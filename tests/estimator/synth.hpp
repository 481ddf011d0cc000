// Synthetic walking truth for the estimator tests: analytic torso motion
// R(t), p(t) (so v, omega and specific force are exact) and alternating
// stance feet that stay fixed in the world while in stance.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "rtc_inekf.h"
#include "rtc_inekf_math.h"

namespace synth {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

inline Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
inline Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }
inline Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

struct Pose {
  Matrix3d R;         // body -> world
  Vector3d p, v, acc; // world position, velocity, acceleration
  Vector3d w_body;    // body angular rate
  Vector3d f_body;    // specific force R^T (acc - g)
};

// Smooth torso motion walking forward at vx along world x with sway.
struct Motion {
  double vx = 0.5;
  // Euler angles z-y-x: value, rate. Sinusoids a*sin(2 pi f t + ph) + c.
  static void sinus(double a, double f, double ph, double c, double t, double *x, double *xd,
                    double *xdd) {
    const double w = 2 * kPi * f;
    *x = c + a * std::sin(w * t + ph);
    *xd = a * w * std::cos(w * t + ph);
    if (xdd) *xdd = -a * w * w * std::sin(w * t + ph);
  }
  Pose at(double t) const {
    Pose s;
    double r, rd, th, thd, ps, psd, q;
    sinus(0.03, 0.9, 0.0, 0.0, t, &r, &rd, nullptr);
    sinus(0.02, 1.3, 0.5, 0.05, t, &th, &thd, nullptr);
    sinus(0.10, 0.25, 0.0, 0.2, t, &ps, &psd, nullptr);
    s.R = Rz(ps) * Ry(th) * Rx(r);
    // Body rates of a z-y-x Euler sequence.
    s.w_body = Vector3d(rd - psd * std::sin(th), thd * std::cos(r) + psd * std::cos(th) * std::sin(r),
                        -thd * std::sin(r) + psd * std::cos(th) * std::cos(r));
    double x, xd, xdd, y, yd, ydd, z, zd, zdd;
    sinus(0.02, 2.5, 0.0, 0.0, t, &x, &xd, &xdd);
    sinus(0.03, 1.25, 0.0, 0.0, t, &y, &yd, &ydd);
    sinus(0.01, 2.5, kPi / 2, 0.8, t, &z, &zd, &zdd);
    (void)q;
    s.p = Vector3d(vx * t + x, y, z);
    s.v = Vector3d(vx + xd, yd, zd);
    s.acc = Vector3d(xdd, ydd, zdd);
    s.f_body = s.R.transpose() * (s.acc - Vector3d(0, 0, -kG));
    return s;
  }
};

struct Noise {
  double gyro = 0, accel = 0;  // continuous densities (per sqrt(Hz))
  double fk = 0;               // m std per axis
  double fk_vel = 0;           // m/s std per axis (baseline's J qdot)
  double slip = 0;             // m/s/sqrt(Hz): stance foot random walk in body axes
  Vector3d bg = Vector3d::Zero(), ba = Vector3d::Zero();  // constant biases
};

// One tick of sensor data: IMU over [t, t+dt] (midpoint sample), legs at t+dt.
struct Tick {
  rtc_inekf_imu imu;
  int contact[RTC_INEKF_MAX_FEET];
  double fk[RTC_INEKF_MAX_FEET][3];
  double fk_cov[RTC_INEKF_MAX_FEET][3][3];
  double fk_vel[RTC_INEKF_MAX_FEET][3];
  double gyro_true[3];
  Pose truth;  // at t+dt
};

// Alternating gait: step period Ts, double support ds at each exchange.
class Walker {
 public:
  Walker(double dt, Noise n, unsigned seed) : dt_(dt), n_(n), rng_(seed) {
    for (int i = 0; i < 2; ++i) {
      stance_[i] = false;
      foot_[i] = Vector3d::Zero();
    }
  }
  double time() const { return t_; }
  Motion motion;
  double Ts = 0.4, ds = 0.05;

  bool in_stance(int i, double t) const {
    const double ph = std::fmod(t, 2 * Ts);
    if (i == 0) return !(ph >= Ts + ds && ph < 2 * Ts - ds);
    return !(ph >= ds && ph < Ts - ds);
  }

  Tick next() {
    Tick k;
    const Pose mid = motion.at(t_ + 0.5 * dt_);
    t_ += dt_;
    k.truth = motion.at(t_);
    std::normal_distribution<double> N(0.0, 1.0);
    for (int a = 0; a < 3; ++a) {
      k.gyro_true[a] = mid.w_body[a];
      k.imu.gyro[a] = mid.w_body[a] + n_.bg[a] + n_.gyro / std::sqrt(dt_) * N(rng_);
      k.imu.accel[a] = mid.f_body[a] + n_.ba[a] + n_.accel / std::sqrt(dt_) * N(rng_);
    }
    for (int i = 0; i < 2; ++i) legs(i, k, N);
    return k;
  }

  const Vector3d &foot(int i) const { return foot_[i]; }

 private:
  void legs(int i, Tick &k, std::normal_distribution<double> &N) {
    const bool st = in_stance(i, t_);
    if (st && !stance_[i]) {  // touchdown: land beside and a little ahead of the hip
      const double side = i == 0 ? 0.1 : -0.1;
      foot_[i] = k.truth.p + k.truth.R * Vector3d(0.05, side, 0.0);
      foot_[i].z() = 0.0;
    }
    stance_[i] = st;
    const Pose &s = k.truth;
    if (st && n_.slip > 0) {  // the filter's contact model: a slow random walk
      const Vector3d w(N(rng_), N(rng_), N(rng_));
      foot_[i] += s.R * (n_.slip * std::sqrt(dt_) * w);
    }
    // In swing the foot hangs below the hip; the filter must ignore it.
    const Vector3d fk = st ? Vector3d(s.R.transpose() * (foot_[i] - s.p))
                           : Vector3d(0.0, i == 0 ? 0.1 : -0.1, -0.6);
    const Vector3d fkv = -s.w_body.cross(fk) - (st ? Vector3d(s.R.transpose() * s.v) : Vector3d::Zero());
    k.contact[i] = st ? 1 : 0;
    for (int a = 0; a < 3; ++a) {
      k.fk[i][a] = fk[a] + n_.fk * N(rng_);
      k.fk_vel[i][a] = fkv[a] + n_.fk_vel * N(rng_);
      for (int b = 0; b < 3; ++b) k.fk_cov[i][a][b] = a == b ? std::max(n_.fk * n_.fk, 1e-10) : 0.0;
    }
  }

  double dt_, t_ = 0.0;
  Noise n_;
  std::mt19937 rng_;
  bool stance_[2];
  Vector3d foot_[2];
};

// Helpers on the filter's fixed-size storage.
inline Matrix3d R_of(const rtc_inekf &f) {
  Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = f.R[i][j];
  return R;
}
inline Vector3d v_of(const rtc_inekf &f) { return Vector3d(f.v[0], f.v[1], f.v[2]); }

// Active sub-covariance (dimension rtc_inekf_dim).
inline Eigen::MatrixXd active_cov(const rtc_inekf &f) {
  int idx[RTC_INEKF_NMAX], n = 0;
  for (int b = 0; b < RTC_INEKF_NBLK; ++b)
    if (rtc_inekf_block_active(&f, b))
      for (int a = 0; a < 3; ++a) idx[n++] = 3 * b + a;
  Eigen::MatrixXd P(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) P(i, j) = f.P[idx[i]][idx[j]];
  return P;
}

// True if the active covariance is exactly symmetric and Cholesky succeeds.
inline bool active_cov_spd(const rtc_inekf &f) {
  const Eigen::MatrixXd P = active_cov(f);
  if (!P.allFinite() || (P - P.transpose()).cwiseAbs().maxCoeff() != 0.0) return false;
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  return llt.info() == Eigen::Success;
}

// Right-invariant error xi = Log(X_true X_est^-1) (group blocks) and
// b_true - b_est (bias blocks), in the covariance's 21-entry block order; the
// true state is given as the nominal fields of another rtc_inekf.
inline Eigen::Matrix<double, RTC_INEKF_NMAX, 1> error_between(const rtc_inekf &truth,
                                                             const rtc_inekf &est) {
  const Matrix3d dR = R_of(truth) * R_of(est).transpose();
  const Eigen::AngleAxisd aa(dR);
  const Vector3d phi = aa.angle() * aa.axis();
  double ph[3] = {phi[0], phi[1], phi[2]}, J[3][3];
  rtc_inekf_so3_gammas(ph, nullptr, J, nullptr);
  Matrix3d Jl;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Jl(i, j) = J[i][j];
  const Matrix3d Jinv = Jl.inverse();
  auto vec = [](const double *x) { return Vector3d(x[0], x[1], x[2]); };
  Eigen::Matrix<double, RTC_INEKF_NMAX, 1> e = Eigen::Matrix<double, RTC_INEKF_NMAX, 1>::Zero();
  e.segment<3>(0) = phi;
  e.segment<3>(3 * RTC_INEKF_BLK_V) = Jinv * (vec(truth.v) - dR * vec(est.v));
  e.segment<3>(3 * RTC_INEKF_BLK_P) = Jinv * (vec(truth.p) - dR * vec(est.p));
  for (int i = 0; i < RTC_INEKF_MAX_FEET; ++i)
    if (est.foot_active[i])
      e.segment<3>(3 * (RTC_INEKF_BLK_D0 + i)) = Jinv * (vec(truth.d[i]) - dR * vec(est.d[i]));
  e.segment<3>(3 * RTC_INEKF_BLK_BG) = vec(truth.bg) - vec(est.bg);
  e.segment<3>(3 * RTC_INEKF_BLK_BA) = vec(truth.ba) - vec(est.ba);
  return e;
}

// The truth of a synthetic pose as filter fields (feet and biases given).
inline void pose_to_state(const Pose &s, const Vector3d &bg, const Vector3d &ba, rtc_inekf *t) {
  for (int i = 0; i < 3; ++i) {
    t->v[i] = s.v[i];
    t->p[i] = s.p[i];
    t->bg[i] = bg[i];
    t->ba[i] = ba[i];
    for (int j = 0; j < 3; ++j) t->R[i][j] = s.R(i, j);
  }
}

// Start the filter near the truth: exact yaw (unobservable), zero tilt, v = 0.
inline void start_filter(rtc_inekf &f, const Pose &s0) {
  const double yaw = std::atan2(s0.R(1, 0), s0.R(0, 0));
  const Matrix3d R0 = Rz(yaw);
  double R[3][3], v[3] = {0, 0, 0}, p[3];
  for (int i = 0; i < 3; ++i) {
    p[i] = s0.p[i];
    for (int j = 0; j < 3; ++j) R[i][j] = R0(i, j);
  }
  rtc_inekf_set_state(&f, R, v, p);
}

}  // namespace synth
