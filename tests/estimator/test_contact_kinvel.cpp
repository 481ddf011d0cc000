// Contact detector (threshold + hysteresis + debounce) and the kinematic
// velocity baseline.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rtc_inekf_contact.h"
#include "rtc_inekf_kinvel.h"
#include "synth.hpp"

namespace {
const double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TEST(InekfContactTest, SwitchesOnAboveOnThresholdAndOffBelowOffThreshold) {
  rtc_inekf_contact_params p = {60.0, 20.0, 0};
  rtc_inekf_contact c;
  ASSERT_EQ(rtc_inekf_contact_init(&c, &p), 0);
  int out[2];
  const double seq[] = {0, 59, 61, 40, 21, 19, 40, 59, 61};
  const int want[] = {0, 0, 1, 1, 1, 0, 0, 0, 1};
  for (int k = 0; k < 9; ++k) {
    const double fz[2] = {seq[k], 0.0};
    rtc_inekf_contact_step(&c, fz, out);
    EXPECT_EQ(out[0], want[k]) << "sample " << k;
    EXPECT_EQ(out[1], 0);
  }
  EXPECT_EQ(c.switches, 3u);
}

TEST(InekfContactTest, NoisyForceInsideHysteresisBandDoesNotChatter) {
  rtc_inekf_contact_params p;
  rtc_inekf_contact_params_default(&p);
  rtc_inekf_contact c;
  ASSERT_EQ(rtc_inekf_contact_init(&c, &p), 0);
  int out[2];
  for (int k = 0; k < 1000; ++k) {  // force hovering at 40 +- 15 N, toggling sign every tick
    const double f = 40.0 + (k % 2 ? 15.0 : -15.0);
    const double fz[2] = {f, k < 500 ? 200.0 : f};
    rtc_inekf_contact_step(&c, fz, out);
  }
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 1);  // was on at 200 N, stays on within the band
  EXPECT_EQ(c.switches, 1u);
}

TEST(InekfContactTest, DebounceNeedsConsecutiveSamplesAndNanHoldsState) {
  rtc_inekf_contact_params p = {60.0, 20.0, 2};
  rtc_inekf_contact c;
  ASSERT_EQ(rtc_inekf_contact_init(&c, &p), 0);
  int out[2];
  const double spikes[] = {100, 0, 100, 100, 0};  // never three in a row
  for (double f : spikes) {
    const double fz[2] = {f, f};
    rtc_inekf_contact_step(&c, fz, out);
    EXPECT_EQ(out[0], 0);
  }
  for (int k = 0; k < 3; ++k) {
    const double fz[2] = {100, 100};
    rtc_inekf_contact_step(&c, fz, out);
  }
  EXPECT_EQ(out[0], 1);
  const double fz[2] = {kNaN, 100};
  rtc_inekf_contact_step(&c, fz, out);
  EXPECT_EQ(out[0], 1);
  EXPECT_EQ(c.nonfinite, 1u);
  rtc_inekf_contact_params bad = {10.0, 20.0, 0};
  EXPECT_EQ(rtc_inekf_contact_init(&c, &bad), -1);
}

TEST(InekfKinvelTest, RecoversTrueVelocityFromExactStanceKinematics) {
  rtc_inekf_kinvel_params p;
  rtc_inekf_kinvel_params_default(&p);
  p.cutoff_hz = 200.0;  // little lag, so the figure measures the kinematics, not the filter
  rtc_inekf_kinvel k;
  ASSERT_EQ(rtc_inekf_kinvel_init(&k, &p), 0);
  synth::Walker w(1e-3, synth::Noise{}, 1);
  double worst = 0;
  for (int i = 0; i < 3000; ++i) {
    const synth::Tick t = w.next();
    double R[3][3], gyro[3];
    for (int a = 0; a < 3; ++a) {
      gyro[a] = t.truth.w_body[a];
      for (int b = 0; b < 3; ++b) R[a][b] = t.truth.R(a, b);
    }
    ASSERT_EQ(rtc_inekf_kinvel_step(&k, R, gyro, t.contact, t.fk, t.fk_vel, 1e-3), 0);
    if (i > 100) worst = std::max(worst, (synth::Vector3d(k.v[0], k.v[1], k.v[2]) - t.truth.v).norm());
  }
  EXPECT_LT(worst, 0.01);  // first-order lag of a 200 Hz low-pass on a 2.5 Hz sway
}

TEST(InekfKinvelTest, HoldsEstimateOnNonFiniteInputOrNoStance) {
  rtc_inekf_kinvel_params p;
  rtc_inekf_kinvel_params_default(&p);
  rtc_inekf_kinvel k;
  ASSERT_EQ(rtc_inekf_kinvel_init(&k, &p), 0);
  const double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, w[3] = {0, 0, 0};
  const double fk[2][3] = {{0, 0.1, -0.8}, {0, -0.1, -0.8}};
  const double fv[2][3] = {{-0.5, 0, 0}, {-0.5, 0, 0}};
  const int both[2] = {1, 1}, none[2] = {0, 0};
  ASSERT_EQ(rtc_inekf_kinvel_step(&k, R, w, both, fk, fv, 1e-3), 0);
  EXPECT_NEAR(k.v[0], 0.5, 1e-12);  // first sample initialises the filter
  const double bad[2][3] = {{0, kNaN, -0.8}, {0, -0.1, -0.8}};
  EXPECT_EQ(rtc_inekf_kinvel_step(&k, R, w, both, bad, fv, 1e-3), -1);
  EXPECT_EQ(rtc_inekf_kinvel_step(&k, R, w, none, fk, fv, 1e-3), 0);
  EXPECT_NEAR(k.v[0], 0.5, 1e-12);
  EXPECT_EQ(k.nonfinite, 1u);
  EXPECT_EQ(k.no_stance, 1u);
}
