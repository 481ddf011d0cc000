// Gait Generation: library interpolation and the phase / stance state machine.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

extern "C" {
#include "cosmos_gaitlib.h"
#include "rtc/rtc.h"
}

namespace {

// The library is sorted by slope, then speed: the level entries come first.
int fastest_level() {
  int i = 0;
  while (i + 1 < RTC_GAIT_COUNT && rtc_gaitlib_gaits[i + 1].slope == 0) ++i;
  return i;
}

TEST(GaitLookupTest, IsExactAtLibraryGridPoints) {
  for (int i = 0; i < RTC_GAIT_COUNT; ++i) {
    const rtc_gait& g = rtc_gaitlib_gaits[i];
    if (g.slope != 0) continue;  // the level lookup serves the zero-slope entries only
    for (int k = 0; k < RTC_GAIT_NPHASE; ++k) {
      rtc_gait_sample s;
      rtc_gait_lookup(g.target_speed, (double)k / (RTC_GAIT_NPHASE - 1), &s);
      EXPECT_DOUBLE_EQ(s.body_x, g.body_x[k]) << "gait " << i << " sample " << k;
      EXPECT_DOUBLE_EQ(s.body_z, g.body_z[k]);
      EXPECT_DOUBLE_EQ(s.swing_x, g.swing_x[k]);
      EXPECT_DOUBLE_EQ(s.swing_z, g.swing_z[k]);
      EXPECT_DOUBLE_EQ(s.tau[3], g.tau[k][3]);
      EXPECT_DOUBLE_EQ(s.step_time, g.step_time);
    }
  }
}

TEST(GaitLookupTest, IsContinuousInPhaseAndSpeed) {
  const double vmax = rtc_gaitlib_gaits[fastest_level()].target_speed;
  const double eps = 1e-7;
  for (double v = 0; v <= vmax; v += vmax / 37) {
    for (double ph = 0; ph < 1 - eps; ph += 1.0 / 113) {
      rtc_gait_sample a, b, c;
      rtc_gait_lookup(v, ph, &a);
      rtc_gait_lookup(v, ph + eps, &b);
      rtc_gait_lookup(v + eps, ph, &c);
      EXPECT_NEAR(a.swing_x, b.swing_x, 1e-5);
      EXPECT_NEAR(a.swing_z, b.swing_z, 1e-5);
      EXPECT_NEAR(a.body_x, b.body_x, 1e-5);
      EXPECT_NEAR(a.swing_x, c.swing_x, 1e-5);
      EXPECT_NEAR(a.body_x, c.body_x, 1e-5);
    }
  }
}

TEST(GaitLookupTest, InterpolatesLinearlyBetweenLibrarySpeeds) {
  ASSERT_GE(RTC_GAIT_COUNT, 2);
  const rtc_gait &g0 = rtc_gaitlib_gaits[0], &g1 = rtc_gaitlib_gaits[1];
  rtc_gait_sample s;
  rtc_gait_lookup(0.25 * g0.target_speed + 0.75 * g1.target_speed, 1.0, &s);
  EXPECT_NEAR(s.swing_x, 0.25 * g0.swing_x[RTC_GAIT_NPHASE - 1] + 0.75 * g1.swing_x[RTC_GAIT_NPHASE - 1], 1e-12);
}

TEST(GaitLookupTest, ClampsSpeedAndPhaseOutsideTheLibrary) {
  rtc_gait_sample a, b;
  rtc_gait_lookup(100.0, 2.0, &a);
  rtc_gait_lookup(rtc_gaitlib_gaits[fastest_level()].target_speed, 1.0, &b);
  EXPECT_DOUBLE_EQ(a.swing_x, b.swing_x);
  rtc_gait_lookup(-5.0, NAN, &a);
  EXPECT_DOUBLE_EQ(a.swing_x, rtc_gaitlib_gaits[0].swing_x[0]);
}

TEST(GaitLibraryTest, EveryGaitIsLabelledBootstrapOrConvergedOptimised) {
  for (int i = 0; i < RTC_GAIT_COUNT; ++i) {
    const rtc_gait_provenance& p = rtc_gaitlib_provenance[i];
    if (std::string(p.name).rfind("bootstrap", 0) == 0 || std::string(RTC_GAITLIB_IPOPT_VERSION).empty()) {
      EXPECT_STREQ(p.status, "bootstrap_not_optimised") << p.name;
    } else {
      // "Solve_Succeeded", or "Solve_Succeeded (stored, re-evaluated)" when the export
      // re-checked a stored converged solution against the current constraints.
      EXPECT_EQ(std::string(p.status).rfind("Solve_Succeeded", 0), 0u) << p.name << ": " << p.status;
      EXPECT_LE(p.max_constraint_violation, 1e-6) << p.name;
    }
  }
  EXPECT_EQ(std::string(RTC_GAITLIB_MODEL_HASH).size(), 64u);
}

class GaitGenTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rtc_params_default(&p);
    rtc_gaitgen_init(&g);
  }
  rtc_params p;
  rtc_gaitgen g;
};

TEST_F(GaitGenTest, FallsBackToTheStepTimeWithoutTouchdown) {
  const int n = (int)std::lround(rtc_gaitlib_gaits[0].step_time / p.dt);
  int k = 0;
  while (!rtc_gaitgen_step(&g, &p, 0.0, 0) && k < 10 * n) ++k;
  EXPECT_NEAR(k + 1, n, 1);
  EXPECT_EQ(g.stance, RTC_RIGHT);
  EXPECT_EQ(g.phase, 0.0);
}

TEST_F(GaitGenTest, SwitchesAtTouchdownAfterTheMinimumPhase) {
  while (g.phase < p.min_phase_touchdown - 0.05) ASSERT_EQ(rtc_gaitgen_step(&g, &p, 0.0, 0), 0);
  EXPECT_EQ(rtc_gaitgen_step(&g, &p, 0.0, 1), 0) << "touchdown too early must be ignored";
  while (g.phase < p.min_phase_touchdown) rtc_gaitgen_step(&g, &p, 0.0, 0);
  EXPECT_EQ(rtc_gaitgen_step(&g, &p, 0.0, 1), 1);
  EXPECT_EQ(g.stance, RTC_RIGHT);
  EXPECT_EQ(g.steps, 1);
}

}  // namespace
