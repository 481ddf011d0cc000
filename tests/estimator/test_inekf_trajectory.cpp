// Behaviour of the InEKF on a synthetic walking trajectory with known truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "rtc_inekf.h"
#include "rtc_inekf_kinvel.h"
#include "rtc_inekf_math.h"
#include "synth.hpp"

using namespace synth;

namespace {

constexpr double kDt = 1e-3;

struct RunStats {
  double v_err_max_late = 0;  // max |v error| over the last half
  double v_rms_late = 0;      // RMS |v error| over the last half
  double base_rms_late = 0;   // baseline RMS over the last half
  double tilt_err_late = 0;   // max roll/pitch error, rad
  bool spd = true;
  uint32_t faults = 0;
};

RunStats run(const Noise &n, double T, unsigned seed, int estimate_bias) {
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  prm.estimate_bias = estimate_bias;
  static rtc_inekf f;
  EXPECT_EQ(rtc_inekf_init(&f, &prm), 0);
  rtc_inekf_kinvel_params kp;
  rtc_inekf_kinvel_params_default(&kp);
  rtc_inekf_kinvel base;
  rtc_inekf_kinvel_init(&base, &kp);
  Walker w(kDt, n, seed);
  start_filter(f, w.motion.at(0.0));
  RunStats st;
  const int N = (int)std::lround(T / kDt);
  double se = 0, sb = 0;
  int cnt = 0;
  for (int k = 0; k < N; ++k) {
    const Tick tk = w.next();
    rtc_inekf_step(&f, &tk.imu, tk.contact, tk.fk, tk.fk_cov, kDt);
    double gyro_c[3];
    for (int a = 0; a < 3; ++a) gyro_c[a] = tk.imu.gyro[a] - f.bg[a];
    rtc_inekf_kinvel_step(&base, f.R, gyro_c, tk.contact, tk.fk, tk.fk_vel, kDt);
    if (k % 100 == 0) st.spd = st.spd && active_cov_spd(f);
    if (k < N / 2) continue;
    const double e = (v_of(f) - tk.truth.v).norm();
    const double eb = (Vector3d(base.v[0], base.v[1], base.v[2]) - tk.truth.v).norm();
    st.v_err_max_late = std::max(st.v_err_max_late, e);
    se += e * e;
    sb += eb * eb;
    cnt++;
    // Tilt error: angle between the estimated and true gravity directions in body.
    const Vector3d zt = tk.truth.R.transpose().col(2), ze = R_of(f).transpose().col(2);
    st.tilt_err_late = std::max(st.tilt_err_late, std::acos(std::min(1.0, zt.dot(ze))));
  }
  st.v_rms_late = std::sqrt(se / cnt);
  st.base_rms_late = std::sqrt(sb / cnt);
  st.faults = f.faults;
  return st;
}

}  // namespace

TEST(InekfTrajectoryTest, ConvergesToTrueVelocityWithExactMeasurements) {
  for (int bias = 0; bias <= 1; ++bias) {
    const RunStats s = run(Noise{}, 10.0, 1, bias);
    std::printf("[exact, bias=%d] v err max %.2e m/s, rms %.2e m/s, tilt %.2e rad; "
                "baseline rms %.2e m/s\n",
                bias, s.v_err_max_late, s.v_rms_late, s.tilt_err_late, s.base_rms_late);
    EXPECT_LT(s.v_err_max_late, 1e-3);
    EXPECT_LT(s.tilt_err_late, 1e-3);
    EXPECT_TRUE(s.spd);
    EXPECT_EQ(s.faults, 0u);
  }
}

TEST(InekfTrajectoryTest, TracksTrueVelocityWithNoiseAndBiases) {
  Noise n;
  n.gyro = 0.002;   // rad/s/sqrt(Hz): a MEMS gyro (~10x a BMI088), under the filter's 0.005
  n.accel = 0.02;   // m/s^2/sqrt(Hz): ~10x a BMI088, under the filter's 0.05
  n.fk = 0.002;     // m
  n.fk_vel = 0.05;  // m/s (baseline only)
  n.bg = Vector3d(0.004, -0.003, 0.002);
  n.ba = Vector3d(0.05, -0.04, 0.03);
  const RunStats s = run(n, 20.0, 7, 1);
  std::printf("[noisy+bias] v err max %.3f m/s, rms %.4f m/s, tilt %.4f rad; baseline rms %.4f m/s\n",
              s.v_err_max_late, s.v_rms_late, s.tilt_err_late, s.base_rms_late);
  EXPECT_LT(s.v_rms_late, 0.035);
  EXPECT_LT(s.v_err_max_late, 0.12);
  EXPECT_LT(s.tilt_err_late, 0.02);
  EXPECT_TRUE(s.spd);
}

namespace {

double nees(const rtc_inekf &f, const Eigen::Matrix<double, RTC_INEKF_NMAX, 1> &e,
            const int *blocks, int nb) {
  Eigen::VectorXd x(3 * nb);
  Eigen::MatrixXd P(3 * nb, 3 * nb);
  for (int a = 0; a < nb; ++a) {
    x.segment<3>(3 * a) = e.segment<3>(3 * blocks[a]);
    for (int b = 0; b < nb; ++b)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) P(3 * a + i, 3 * b + j) = f.P[3 * blocks[a] + i][3 * blocks[b] + j];
  }
  return x.dot(P.ldlt().solve(x));
}

}  // namespace

// Monte Carlo with noise drawn from the filter's own model (IMU white noise,
// FK noise, foot slip, biases from the prior): the average normalised
// estimation error squared (ANEES) should be near the number of dimensions.
TEST(InekfTrajectoryTest, NormalisedEstimationErrorMatchesDimensionWhenNoiseMatchesModel) {
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  const int runs = 20, ticks = 8000, skip = 1000;
  const int vel[] = {RTC_INEKF_BLK_V};
  const int rot_vel[] = {RTC_INEKF_BLK_R, RTC_INEKF_BLK_V};
  const int all[] = {RTC_INEKF_BLK_R, RTC_INEKF_BLK_V, RTC_INEKF_BLK_P, RTC_INEKF_BLK_BG,
                     RTC_INEKF_BLK_BA};
  double sum_v = 0, sum_rv = 0, sum_all = 0;
  long cnt = 0;
  std::mt19937 rng(42);
  std::normal_distribution<double> N(0.0, 1.0);
  static rtc_inekf f, truth;
  for (int r = 0; r < runs; ++r) {
    Noise n;
    n.gyro = prm.gyro_noise;
    n.accel = prm.accel_noise;
    n.fk = 0.003;
    n.slip = prm.contact_noise;
    for (int a = 0; a < 3; ++a) {
      n.bg[a] = prm.prior_gyro_bias * N(rng);
      n.ba[a] = prm.prior_accel_bias * N(rng);
    }
    ASSERT_EQ(rtc_inekf_init(&f, &prm), 0);
    Walker w(kDt, n, 100 + r);
    start_filter(f, w.motion.at(0.0));
    for (int k = 0; k < ticks; ++k) {
      const Tick tk = w.next();
      rtc_inekf_step(&f, &tk.imu, tk.contact, tk.fk, tk.fk_cov, kDt);
      if (k < skip || k % 10) continue;
      truth = f;  // copies the feet: their error is not part of these figures
      pose_to_state(tk.truth, n.bg, n.ba, &truth);
      const auto e = error_between(truth, f);
      sum_v += nees(f, e, vel, 1);
      sum_rv += nees(f, e, rot_vel, 2);
      sum_all += nees(f, e, all, 5);
      cnt++;
    }
  }
  const double av = sum_v / cnt, arv = sum_rv / cnt, aall = sum_all / cnt;
  std::printf("ANEES over %d runs: velocity %.2f (dof 3), R+v %.2f (dof 6), "
              "R+v+p+biases %.2f (dof 15)\n", runs, av, arv, aall);
  // Bands wide enough for linearisation effects, tight enough to catch a
  // filter that is over- or under-confident by a factor of 2.
  EXPECT_GT(av, 1.5);
  EXPECT_LT(av, 6.0);
  EXPECT_GT(arv, 3.0);
  EXPECT_LT(arv, 12.0);
  EXPECT_GT(aall, 7.5);
  EXPECT_LT(aall, 30.0);
}
