// The InEKF under hostile input: saturation, contact chatter and a million
// steps of random but physically bounded data.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "rtc_inekf.h"
#include "synth.hpp"

using namespace synth;

namespace {

constexpr double kDt = 1e-3;

Noise mems_noise() {
  Noise n;
  n.gyro = 0.002;
  n.accel = 0.02;
  n.fk = 0.002;
  n.bg = Vector3d(0.004, -0.003, 0.002);
  n.ba = Vector3d(0.05, -0.04, 0.03);
  return n;
}

// Runs the walker through the filter; `edit` may change a tick's data
// (k = tick index) before the filter sees it. Returns per-tick |v error|.
template <class Edit>
std::vector<double> run_edited(rtc_inekf &f, const rtc_inekf_params &prm, int ticks, unsigned seed,
                               Edit edit, bool *spd) {
  EXPECT_EQ(rtc_inekf_init(&f, &prm), 0);
  Walker w(kDt, mems_noise(), seed);
  start_filter(f, w.motion.at(0.0));
  std::vector<double> err(ticks);
  *spd = true;
  for (int k = 0; k < ticks; ++k) {
    Tick tk = w.next();
    edit(k, tk);
    rtc_inekf_step(&f, &tk.imu, tk.contact, tk.fk, tk.fk_cov, kDt);
    err[k] = (v_of(f) - tk.truth.v).norm();
    if (k % 50 == 0) *spd = *spd && active_cov_spd(f);
    if (!std::isfinite(err[k])) *spd = false;
  }
  return err;
}

double max_over(const std::vector<double> &e, int a, int b) {
  double m = 0;
  for (int k = a; k < b; ++k) m = std::max(m, e[k]);
  return m;
}

}  // namespace

TEST(InekfRobustnessTest, SaturatedImuIsClampedFlaggedAndFilterRecovers) {
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  static rtc_inekf f;
  bool spd;
  // A hard impact at t = 4 s: 20 ms of accelerometer readings far beyond the
  // 16 g range and 10 ms of roll rate beyond 2000 deg/s. The clamped values are
  // wrong by up to 1e4 m/s^2 and 65 rad/s; contacts must pull the estimate back.
  auto spike = [](int k, Tick &t) {
    if (k >= 4000 && k < 4020) t.imu.accel[0] = 1e4;
    if (k >= 4000 && k < 4010) t.imu.gyro[0] = 100.0;
  };
  const auto e = run_edited(f, prm, 8000, 5, spike, &spd);
  std::printf("saturation spike: max |v err| before %.3f, during+100ms %.3f, last 2 s %.3f m/s\n",
              max_over(e, 2000, 4000), max_over(e, 4000, 4100), max_over(e, 6000, 8000));
  EXPECT_TRUE(spd);
  EXPECT_TRUE(f.faults & RTC_INEKF_FAULT_IMU_SATURATED);
  EXPECT_EQ(f.counts.saturated, 20u);
  EXPECT_LT(max_over(e, 4000, 8000), 3.0);   // bounded during the fault
  EXPECT_LT(max_over(e, 6000, 8000), 0.06);  // back to normal accuracy
}

TEST(InekfRobustnessTest, SensorRangeBelowTrueMotionStaysBounded) {
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  prm.accel_max = 11.0;  // the sway drives |f_z| past this every step
  prm.gyro_max = 0.2;
  static rtc_inekf f;
  bool spd;
  const auto e = run_edited(f, prm, 10000, 6, [](int, Tick &) {}, &spd);
  std::printf("clamped range: %u saturated ticks, max |v err| last 5 s %.3f m/s\n",
              f.counts.saturated, max_over(e, 5000, 10000));
  EXPECT_GT(f.counts.saturated, 1000u);
  EXPECT_TRUE(spd);
  EXPECT_LT(max_over(e, 5000, 10000), 0.3);
}

// A foot flag that toggles every tick never yields a measurement (each
// touchdown only initialises the foot): the filter must do no worse than
// with no contact at all, stay SPD, and reconverge once the chatter stops.
TEST(InekfRobustnessTest, ContactChatterEveryTickDoesNotDiverge) {
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  static rtc_inekf f;
  bool spd1, spd2, spd3;
  const int a = 3000, b = 6000, n = 9000;
  auto chatter_true = [&](int k, Tick &t) {  // real stance flags, chopped
    if (k >= a && k < b)
      for (int i = 0; i < 2; ++i) t.contact[i] = t.contact[i] && (k % 2);
  };
  auto chatter_any = [&](int k, Tick &t) {  // flags ignore the truth: swing feet too
    if (k >= a && k < b) t.contact[0] = t.contact[1] = k % 2;
  };
  auto no_contact = [&](int k, Tick &t) {
    if (k >= a && k < b) t.contact[0] = t.contact[1] = 0;
  };
  const auto e1 = run_edited(f, prm, n, 9, chatter_true, &spd1);
  const uint32_t td = f.counts.touchdowns;
  const auto e2 = run_edited(f, prm, n, 9, chatter_any, &spd2);
  const auto e0 = run_edited(f, prm, n, 9, no_contact, &spd3);
  std::printf("chatter: max |v err| during: stance-chopped %.3f, any %.3f, no contact %.3f; "
              "after 2 s: %.3f %.3f %.3f m/s; %u touchdowns\n",
              max_over(e1, a, b), max_over(e2, a, b), max_over(e0, a, b), max_over(e1, b + 2000, n),
              max_over(e2, b + 2000, n), max_over(e0, b + 2000, n), td);
  EXPECT_TRUE(spd1 && spd2 && spd3);
  EXPECT_GT(td, 1000u);
  EXPECT_LE(max_over(e1, a, b), max_over(e0, a, b) * 1.05 + 1e-3);
  EXPECT_LE(max_over(e2, a, b), max_over(e0, a, b) * 1.05 + 1e-3);
  EXPECT_LT(max_over(e1, b + 2000, n), 0.08);
  EXPECT_LT(max_over(e2, b + 2000, n), 0.08);
}

TEST(InekfRobustnessTest, OneFootChatteringDoesNotSpoilTheOther) {
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  static rtc_inekf f;
  bool spd;
  const auto e = run_edited(f, prm, 10000, 11, [](int k, Tick &t) { t.contact[0] = k % 2; }, &spd);
  std::printf("left foot chattering throughout: max |v err| last 5 s %.3f m/s\n",
              max_over(e, 5000, 10000));
  EXPECT_TRUE(spd);
  EXPECT_LT(max_over(e, 5000, 10000), 0.1);
}

// Random, physically bounded input for 1,000,000 ticks: the covariance must
// stay exactly symmetric and positive definite (Cholesky) at every tick.
TEST(InekfRobustnessTest, CovarianceStaysSymmetricPositiveDefiniteOverMillionRandomSteps) {
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  static rtc_inekf f;
  ASSERT_EQ(rtc_inekf_init(&f, &prm), 0);
  std::mt19937 rng(2024);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double w[3] = {0, 0, 0}, acc[3] = {0, 0, 9.81}, fk[2][3] = {{0, 0.1, -0.8}, {0, -0.1, -0.8}};
  const double fk0[2][3] = {{0, 0.1, -0.8}, {0, -0.1, -0.8}};
  int contact[2] = {1, 1};
  double cov[2][3][3];
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, RTC_INEKF_NMAX, RTC_INEKF_NMAX>;
  long bad = 0, first_bad = -1;
  double max_diag = 0, max_v = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < 1000000; ++k) {
    for (int a = 0; a < 3; ++a) {  // smooth, bounded random motion
      w[a] = std::clamp(w[a] + 0.05 * N(rng), -4.0, 4.0);
      acc[a] = std::clamp(acc[a] + 0.2 * N(rng), a == 2 ? 0.0 : -8.0, a == 2 ? 25.0 : 8.0);
      for (int i = 0; i < 2; ++i) fk[i][a] = std::clamp(fk[i][a] + 2e-4 * N(rng), fk0[i][a] - 0.25, fk0[i][a] + 0.25);
    }
    for (int i = 0; i < 2; ++i) {
      if (U(rng) < (k % 50000 < 500 ? 0.5 : 0.004)) contact[i] = !contact[i];  // bursts of chatter
      Eigen::Matrix3d A = Eigen::Matrix3d::Random() * (1e-3 + 1e-2 * U(rng));
      const Eigen::Matrix3d C = A * A.transpose() + 1e-8 * Eigen::Matrix3d::Identity();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) cov[i][a][b] = C(a, b);
    }
    rtc_inekf_imu imu = {{w[0], w[1], w[2]}, {acc[0], acc[1], acc[2]}};
    const double dt = U(rng) < 1e-4 ? 0.5 : kDt * (0.8 + 0.4 * U(rng));
    rtc_inekf_step(&f, &imu, contact, fk, cov, dt);
    int idx[RTC_INEKF_NMAX], n = 0;
    for (int b = 0; b < RTC_INEKF_NBLK; ++b)
      if (rtc_inekf_block_active(&f, b))
        for (int a = 0; a < 3; ++a) idx[n++] = 3 * b + a;
    Mat P(n, n);
    bool sym = true;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        P(i, j) = f.P[idx[i]][idx[j]];
        sym = sym && f.P[idx[i]][idx[j]] == f.P[idx[j]][idx[i]];
      }
    Eigen::LLT<Mat> llt(P);
    if (!sym || llt.info() != Eigen::Success || !P.allFinite()) {
      if (first_bad < 0) first_bad = k;
      bad++;
    }
    max_diag = std::max(max_diag, P.diagonal().maxCoeff());
    max_v = std::max(max_v, v_of(f).norm());
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("1e6 random steps in %.1f s: %ld non-SPD (first at %ld), max diag %.3g, max |v| %.2f m/s, "
              "touchdowns %u, updates rejected %u, dt clamped %u, saturated %u\n",
              secs, bad, first_bad, max_diag, max_v, f.counts.touchdowns, f.counts.update_rejected,
              f.counts.dt_clamped, f.counts.saturated);
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(f.counts.update_rejected, 0u);
  EXPECT_TRUE(rtc_inekf_all_finite(&f.R[0][0], 9) && rtc_inekf_all_finite(f.v, 3));
}
