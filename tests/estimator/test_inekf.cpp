// Behaviour of the InEKF block: bad input, contact switches, covariance health.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "rtc_inekf.h"
#include "synth.hpp"

using namespace synth;

namespace {

constexpr double kDt = 1e-3;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

class InekfTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rtc_inekf_params_default(&prm);
    ASSERT_EQ(rtc_inekf_init(&f, &prm), 0);
  }
  // A standing robot: level, at rest, both feet under the hips.
  void stand_tick(int c0, int c1) {
    rtc_inekf_imu imu = {{0, 0, 0}, {0, 0, 9.81}};
    int c[2] = {c0, c1};
    double fk[2][3] = {{0, 0.1, -0.8}, {0, -0.1, -0.8}}, cov[2][3][3] = {};
    for (int i = 0; i < 2; ++i)
      for (int a = 0; a < 3; ++a) cov[i][a][a] = 1e-6;
    rtc_inekf_step(&f, &imu, c, fk, cov, kDt);
  }
  bool same_estimate(const rtc_inekf &a, const rtc_inekf &b) {
    return !std::memcmp(a.R, b.R, sizeof(a.R)) && !std::memcmp(a.v, b.v, sizeof(a.v)) &&
           !std::memcmp(a.p, b.p, sizeof(a.p)) && !std::memcmp(a.d, b.d, sizeof(a.d)) &&
           !std::memcmp(a.P, b.P, sizeof(a.P)) && !std::memcmp(a.bg, b.bg, sizeof(a.bg));
  }
  rtc_inekf_params prm;
  rtc_inekf f;
};

TEST_F(InekfTest, InitRejectsNonPositiveOrNonFiniteParameters) {
  rtc_inekf g;
  rtc_inekf_params bad = prm;
  bad.accel_noise = 0.0;
  EXPECT_EQ(rtc_inekf_init(&g, &bad), -1);
  bad = prm;
  bad.gravity[2] = kNaN;
  EXPECT_EQ(rtc_inekf_init(&g, &bad), -1);
  bad = prm;
  bad.dt_max = bad.dt_min / 2;
  EXPECT_EQ(rtc_inekf_init(&g, &bad), -1);
}

TEST_F(InekfTest, StartsWithDocumentedDimensions) {
  EXPECT_EQ(rtc_inekf_dim(&f), 15);
  prm.estimate_bias = 0;
  ASSERT_EQ(rtc_inekf_init(&f, &prm), 0);
  EXPECT_EQ(rtc_inekf_dim(&f), 9);
  EXPECT_TRUE(active_cov_spd(f));
}

TEST_F(InekfTest, RejectsNonFiniteImuAndHoldsEstimate) {
  for (int k = 0; k < 50; ++k) stand_tick(1, 1);
  const double bad[] = {kNaN, kInf, -kInf};
  for (double x : bad)
    for (int field = 0; field < 3; ++field) {
      const rtc_inekf before = f;
      rtc_inekf_imu imu = {{0, 0, 0}, {0, 0, 9.81}};
      double dt = kDt;
      if (field == 0) imu.gyro[1] = x;
      if (field == 1) imu.accel[2] = x;
      if (field == 2) dt = x;
      int c[2] = {1, 1};
      double fk[2][3] = {{0, 0.1, -0.8}, {0, -0.1, -0.8}}, cov[2][3][3] = {};
      const uint32_t fl = rtc_inekf_step(&f, &imu, c, fk, cov, dt);
      EXPECT_EQ(fl, (uint32_t)RTC_INEKF_FAULT_NONFINITE_IMU);
      EXPECT_TRUE(same_estimate(before, f)) << "field " << field;
    }
  EXPECT_EQ(f.counts.nonfinite, 9u);
  EXPECT_TRUE(f.faults & RTC_INEKF_FAULT_NONFINITE_IMU);
  stand_tick(1, 1);  // good samples continue; the fault stays latched
  EXPECT_TRUE(f.faults & RTC_INEKF_FAULT_NONFINITE_IMU);
  EXPECT_TRUE(rtc_inekf_all_finite(f.v, 3));
  rtc_inekf_clear_faults(&f);
  EXPECT_EQ(f.faults, 0u);
}

TEST_F(InekfTest, SkipsFootWithNonFiniteKinematicsButKeepsPropagating) {
  for (int k = 0; k < 50; ++k) stand_tick(1, 1);
  rtc_inekf_imu imu = {{0, 0, 0}, {0, 0, 9.81}};
  int c[2] = {1, 1};
  double fk[2][3] = {{0, 0.1, -0.8}, {0, kNaN, -0.8}}, cov[2][3][3] = {};
  for (int a = 0; a < 3; ++a) cov[0][a][a] = cov[1][a][a] = 1e-6;
  const uint32_t ticks = f.counts.ticks;
  const uint32_t fl = rtc_inekf_step(&f, &imu, c, fk, cov, kDt);
  EXPECT_EQ(fl, (uint32_t)RTC_INEKF_FAULT_NONFINITE_FK);
  EXPECT_EQ(f.counts.ticks, ticks + 1);
  EXPECT_EQ(f.counts.bad_fk, 1u);
  EXPECT_TRUE(f.foot_active[1]);  // held as it was, not corrupted
  EXPECT_TRUE(rtc_inekf_all_finite(&f.P[0][0], RTC_INEKF_NMAX * RTC_INEKF_NMAX));
  fk[1][1] = -0.1;
  cov[1][2][2] = kInf;
  EXPECT_EQ(rtc_inekf_step(&f, &imu, c, fk, cov, kDt), (uint32_t)RTC_INEKF_FAULT_NONFINITE_FK);
  cov[1][2][2] = -1e-6;
  EXPECT_EQ(rtc_inekf_step(&f, &imu, c, fk, cov, kDt), (uint32_t)RTC_INEKF_FAULT_BAD_FK_COV);
  EXPECT_TRUE(active_cov_spd(f));
  EXPECT_TRUE(rtc_inekf_all_finite(f.v, 3));
}

TEST_F(InekfTest, TouchdownWithNonFiniteKinematicsDoesNotAddFoot) {
  rtc_inekf_imu imu = {{0, 0, 0}, {0, 0, 9.81}};
  int c[2] = {1, 0};
  double fk[2][3] = {{kNaN, 0.1, -0.8}, {0, -0.1, -0.8}}, cov[2][3][3] = {};
  rtc_inekf_step(&f, &imu, c, fk, cov, kDt);
  EXPECT_FALSE(f.foot_active[0]);
  EXPECT_EQ(rtc_inekf_dim(&f), 15);
}

TEST_F(InekfTest, ClampsDtOutsideRangeAndCountsIt) {
  rtc_inekf_imu imu = {{0, 0, 0}, {0, 0, 9.81}};
  int c[2] = {0, 0};
  double fk[2][3] = {}, cov[2][3][3] = {};
  rtc_inekf g = f;
  EXPECT_EQ(rtc_inekf_step(&f, &imu, c, fk, cov, 5.0), (uint32_t)RTC_INEKF_FAULT_DT_RANGE);
  EXPECT_EQ(rtc_inekf_step(&g, &imu, c, fk, cov, prm.dt_max), 0u);
  // Exactly one dt_max of propagation, not 5 s of it.
  EXPECT_EQ(std::memcmp(f.P, g.P, sizeof(f.P)), 0);
  EXPECT_EQ(std::memcmp(f.v, g.v, sizeof(f.v)), 0);
  EXPECT_EQ(rtc_inekf_step(&f, &imu, c, fk, cov, -1.0), (uint32_t)RTC_INEKF_FAULT_DT_RANGE);
  EXPECT_EQ(f.counts.dt_clamped, 2u);
}

TEST_F(InekfTest, TouchdownInitialisesFootFromKinematicsAndCopiesPositionCovariance) {
  double R[3][3], v[3] = {0.3, 0, 0}, p[3] = {1, 2, 0.8};
  const Matrix3d R0 = Rz(0.7) * Ry(0.1);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[i][j] = R0(i, j);
  ASSERT_EQ(rtc_inekf_set_state(&f, R, v, p), 0);
  rtc_inekf_imu imu = {{0, 0, 0}, {0, 0, 0}};
  const Vector3d g_body = R0.transpose() * Vector3d(0, 0, 9.81);
  for (int a = 0; a < 3; ++a) imu.accel[a] = g_body[a];
  int c[2] = {0, 1};
  double fk[2][3] = {{0, 0.1, -0.8}, {0.05, -0.1, -0.75}}, cov[2][3][3] = {};
  for (int a = 0; a < 3; ++a) cov[1][a][a] = 4e-6;
  rtc_inekf_step(&f, &imu, c, fk, cov, kDt);
  ASSERT_TRUE(f.foot_active[1]);
  const Vector3d want = Vector3d(f.p[0], f.p[1], f.p[2]) + R_of(f) * Vector3d(0.05, -0.1, -0.75);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(f.d[1][a], want[a], 1e-12);
  const int d = 3 * (RTC_INEKF_BLK_D0 + 1), pp = 3 * RTC_INEKF_BLK_P;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(f.P[d + a][d + a], f.P[pp + a][pp + a] + 4e-6 + prm.fk_cov_floor, 1e-15);
    for (int j = 0; j < 9; ++j) EXPECT_EQ(f.P[d + a][j], f.P[pp + a][j]);
  }
  EXPECT_EQ(f.counts.touchdowns, 1u);
}

TEST_F(InekfTest, AddingAndMarginalisingFeetKeepsDimensionsAndSpd) {
  for (int bias = 1; bias >= 0; --bias) {
    prm.estimate_bias = bias;
    ASSERT_EQ(rtc_inekf_init(&f, &prm), 0);
    const int base = bias ? 15 : 9;
    EXPECT_EQ(rtc_inekf_dim(&f), base);
    stand_tick(1, 0);
    EXPECT_EQ(rtc_inekf_dim(&f), base + 3);
    for (int k = 0; k < 20; ++k) stand_tick(1, 1);
    EXPECT_EQ(rtc_inekf_dim(&f), base + 6);
    EXPECT_TRUE(active_cov_spd(f));
    // Lift-off of foot 0 (foot 1's sample is NaN, so no update happens this
    // call): the rest of the covariance is exactly what it was.
    const rtc_inekf before = f;
    const int c[2] = {0, 1};
    const double fk[2][3] = {{0, 0.1, -0.8}, {0, kNaN, -0.8}}, cov[2][3][3] = {};
    rtc_inekf_contacts(&f, c, fk, cov);
    EXPECT_EQ(rtc_inekf_dim(&f), base + 3);
    EXPECT_EQ(f.counts.liftoffs, 1u);
    const int o = 3 * RTC_INEKF_BLK_D0;
    for (int i = 0; i < RTC_INEKF_NMAX; ++i)
      for (int j = 0; j < RTC_INEKF_NMAX; ++j) {
        const bool dropped = (i >= o && i < o + 3) || (j >= o && j < o + 3);
        EXPECT_EQ(f.P[i][j], dropped ? 0.0 : before.P[i][j]) << i << "," << j;
      }
    EXPECT_TRUE(active_cov_spd(f));
    for (int k = 0; k < 20; ++k) stand_tick(0, 0);
    EXPECT_EQ(rtc_inekf_dim(&f), base);
    EXPECT_TRUE(active_cov_spd(f));
  }
}

TEST_F(InekfTest, ResetRestoresPriorAndClearsFaultsAndCounters) {
  rtc_inekf fresh = f;
  for (int k = 0; k < 30; ++k) stand_tick(1, 1);
  rtc_inekf_imu imu = {{kNaN, 0, 0}, {0, 0, 9.81}};
  double fk[2][3] = {}, cov[2][3][3] = {};
  rtc_inekf_step(&f, &imu, (const int[2]){1, 1}, fk, cov, kDt);
  ASSERT_NE(f.faults, 0u);
  rtc_inekf_reset(&f);
  EXPECT_TRUE(same_estimate(fresh, f));
  EXPECT_EQ(f.faults, 0u);
  EXPECT_EQ(f.counts.ticks, 0u);
}

// Linearised error dynamics check: push a tiny error xi through the nonlinear
// propagation of truth and estimate, and compare the resulting error with
// the covariance map P -> Phi P Phi^T (process noise ~0, P = xi xi^T).
TEST_F(InekfTest, CovariancePropagationMatchesNonlinearErrorPropagation) {
  prm.gyro_noise = prm.accel_noise = prm.contact_noise = 1e-12;
  prm.gyro_bias_noise = prm.accel_bias_noise = 0.0;
  ASSERT_EQ(rtc_inekf_init(&f, &prm), 0);
  const Pose s = Motion().at(0.37);
  pose_to_state(s, Vector3d(0.01, -0.02, 0.005), Vector3d(0.1, 0.05, -0.08), &f);
  f.foot_active[0] = f.foot_active[1] = 1;
  for (int a = 0; a < 3; ++a) {
    f.d[0][a] = s.p[a] + (a == 1 ? 0.1 : a == 2 ? -0.8 : 0.05);
    f.d[1][a] = s.p[a] + (a == 1 ? -0.1 : a == 2 ? -0.75 : -0.1);
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 1e-5);
  Eigen::Matrix<double, RTC_INEKF_NMAX, 1> xi;
  for (int i = 0; i < RTC_INEKF_NMAX; ++i) xi[i] = N(rng);
  // Truth = Exp(xi) * estimate, biases + zeta: build it through the filter's
  // own retraction by a zero-noise update-free path: copy and apply by hand.
  rtc_inekf truth = f;
  {
    double phi[3] = {xi[0], xi[1], xi[2]}, G0[3][3], G1[3][3];
    rtc_inekf_so3_gammas(phi, G0, G1, nullptr);
    Matrix3d E0, E1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) E0(i, j) = G0[i][j], E1(i, j) = G1[i][j];
    const Matrix3d Rt = E0 * R_of(f);
    auto col = [&](double *x, int blk) {
      const Vector3d y = E0 * Vector3d(x[0], x[1], x[2]) + E1 * xi.segment<3>(3 * blk);
      for (int a = 0; a < 3; ++a) x[a] = y[a];
    };
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) truth.R[i][j] = Rt(i, j);
    col(truth.v, RTC_INEKF_BLK_V);
    col(truth.p, RTC_INEKF_BLK_P);
    col(truth.d[0], RTC_INEKF_BLK_D0);
    col(truth.d[1], RTC_INEKF_BLK_D0 + 1);
    for (int a = 0; a < 3; ++a) {
      truth.bg[a] += xi[3 * RTC_INEKF_BLK_BG + a];
      truth.ba[a] += xi[3 * RTC_INEKF_BLK_BA + a];
    }
  }
  ASSERT_LT((error_between(truth, f) - xi).norm(), 1e-12);
  for (int i = 0; i < RTC_INEKF_NMAX; ++i)
    for (int j = 0; j < RTC_INEKF_NMAX; ++j) f.P[i][j] = xi[i] * xi[j];
  rtc_inekf_imu imu = {{0, 0, 0}, {0, 0, 0}};
  for (int a = 0; a < 3; ++a) imu.gyro[a] = s.w_body[a], imu.accel[a] = s.f_body[a];
  const double dt = 0.01;  // long tick: makes every term of Phi matter
  rtc_inekf_propagate(&f, &imu, dt);
  rtc_inekf_propagate(&truth, &imu, dt);
  const auto xi1 = error_between(truth, f);
  double worst = 0;
  for (int i = 0; i < RTC_INEKF_NMAX; ++i)
    for (int j = 0; j < RTC_INEKF_NMAX; ++j)
      worst = std::max(worst, std::abs(f.P[i][j] - xi1[i] * xi1[j]));
  std::printf("max |Phi xi xi^T Phi^T - xi' xi'^T| = %.3e (|xi'|^2 = %.3e)\n", worst,
              xi1.squaredNorm());
  EXPECT_LT(worst, 1e-3 * xi1.squaredNorm());
}

TEST_F(InekfTest, FkCovarianceIsJacobianTimesEncoderVarianceTimesJacobianTransposed) {
  const double J[3][5] = {{0.1, 0.0, 0.4, 0.2, 0.05}, {0.0, 0.3, 0.0, 0.0, 0.0}, {0.2, 0.1, -0.1, 0.3, 0.0}};
  const double var[5] = {1e-6, 2e-6, 3e-6, 4e-6, 5e-6};
  double cov[3][3];
  ASSERT_EQ(rtc_inekf_fk_cov(&J[0][0], 5, var, 1e-8, cov), 0);
  Eigen::Matrix<double, 3, 5> Je;
  for (int a = 0; a < 3; ++a)
    for (int k = 0; k < 5; ++k) Je(a, k) = J[a][k];
  const Eigen::Matrix3d want = Je * Eigen::Matrix<double, 5, 1>(var[0], var[1], var[2], var[3], var[4])
                                       .asDiagonal() * Je.transpose() + 1e-8 * Eigen::Matrix3d::Identity();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(cov[a][b], want(a, b), 1e-18);
  const double bad_var[5] = {1e-6, kNaN, 0, 0, 0};
  EXPECT_EQ(rtc_inekf_fk_cov(&J[0][0], 5, bad_var, 0.0, cov), -1);
  EXPECT_EQ(rtc_inekf_fk_cov(&J[0][0], 0, var, 0.0, cov), -1);
}

}  // namespace
