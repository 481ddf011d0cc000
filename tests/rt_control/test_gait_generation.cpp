// Gait Generation: library interpolation and the phase / stance state machine.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

extern "C" {
#include "cosmos_gaitlib.h"
#include "rtc/rtc.h"
#include "rtc_gaitlib.h"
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
      rtc_gait_lookup(rtc_gaitlib_default(), g.target_speed, 0.0, (double)k / (RTC_GAIT_NPHASE - 1), &s);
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
      rtc_gait_lookup(rtc_gaitlib_default(), v, 0.0, ph, &a);
      rtc_gait_lookup(rtc_gaitlib_default(), v, 0.0, ph + eps, &b);
      rtc_gait_lookup(rtc_gaitlib_default(), v + eps, 0.0, ph, &c);
      EXPECT_NEAR(a.swing_x, b.swing_x, 1e-5);
      EXPECT_NEAR(a.swing_z, b.swing_z, 1e-5);
      EXPECT_NEAR(a.body_x, b.body_x, 1e-5);
      EXPECT_NEAR(a.swing_x, c.swing_x, 1e-5);
      EXPECT_NEAR(a.body_x, c.body_x, 1e-5);
    }
  }
}

// The rates the IK tracks are the positions' own phase derivative and continuous across
// the library's samples: a staircase of rates is a train of torque steps through the joint
// damping, which made the swing leg ring at the sample rate.
TEST(GaitLookupTest, RatesAreTheContinuousDerivativeOfThePositions) {
  const double h = 1e-6;
  // At the library's own speeds: between them, gaits of different step times are mixed,
  // and the mix of their rates is not the rate of their mix.
  for (int i = 0; i <= fastest_level(); ++i) {
    const double v = rtc_gaitlib_gaits[i].target_speed;
    for (int k = 1; k + 1 < RTC_GAIT_NPHASE; ++k) {
      const double s0 = (double)k / (RTC_GAIT_NPHASE - 1);
      rtc_gait_sample lo, hi, a, b;
      rtc_gait_lookup(rtc_gaitlib_default(), v, 0.0, s0 - h, &lo);
      rtc_gait_lookup(rtc_gaitlib_default(), v, 0.0, s0 + h, &hi);
      const double rate = 1.0 / lo.step_time; /* d(phase)/dt */
      EXPECT_NEAR(lo.swing_vx, hi.swing_vx, 1e-3 * (1 + std::fabs(lo.swing_vx))) << "v " << v << " sample " << k;
      EXPECT_NEAR(lo.swing_vz, hi.swing_vz, 1e-3 * (1 + std::fabs(lo.swing_vz))) << "v " << v << " sample " << k;
      EXPECT_NEAR(lo.body_vz, hi.body_vz, 1e-3 * (1 + std::fabs(lo.body_vz))) << "v " << v << " sample " << k;
      const double sm = s0 + 0.37 / (RTC_GAIT_NPHASE - 1);  // inside an interval
      rtc_gait_lookup(rtc_gaitlib_default(), v, 0.0, sm - h, &a);
      rtc_gait_lookup(rtc_gaitlib_default(), v, 0.0, sm + h, &b);
      EXPECT_NEAR(0.5 * (a.swing_vx + b.swing_vx), (b.swing_x - a.swing_x) / (2 * h) * rate, 1e-4);
      EXPECT_NEAR(0.5 * (a.body_vx + b.body_vx), (b.body_x - a.body_x) / (2 * h) * rate, 1e-4);
    }
  }
}

TEST(GaitLookupTest, InterpolatesLinearlyBetweenLibrarySpeeds) {
  ASSERT_GE(RTC_GAIT_COUNT, 2);
  const rtc_gait &g0 = rtc_gaitlib_gaits[0], &g1 = rtc_gaitlib_gaits[1];
  rtc_gait_sample s;
  rtc_gait_lookup(rtc_gaitlib_default(), 0.25 * g0.target_speed + 0.75 * g1.target_speed, 0.0, 1.0, &s);
  EXPECT_NEAR(s.swing_x, 0.25 * g0.swing_x[RTC_GAIT_NPHASE - 1] + 0.75 * g1.swing_x[RTC_GAIT_NPHASE - 1], 1e-12);
}

TEST(GaitLookupTest, ClampsSpeedAndPhaseOutsideTheLibrary) {
  rtc_gait_sample a, b;
  rtc_gait_lookup(rtc_gaitlib_default(), 100.0, 0.0, 2.0, &a);
  rtc_gait_lookup(rtc_gaitlib_default(), rtc_gaitlib_gaits[fastest_level()].target_speed, 0.0, 1.0, &b);
  EXPECT_DOUBLE_EQ(a.swing_x, b.swing_x);
  rtc_gait_lookup(rtc_gaitlib_default(), -5.0, 0.0, NAN, &a);
  EXPECT_DOUBLE_EQ(a.swing_x, rtc_gaitlib_gaits[0].swing_x[0]);
}

// --- Selection by speed and slope, on a small made-up library (rtc_gait_select) ---

const double kFive = 5.0 * M_PI / 180.0;

rtc_gait make_gait(double v, double slope) {
  rtc_gait g{};
  g.target_speed = v;
  g.slope = slope;
  g.step_time = 0.3;
  return g;
}

// Level 0, 0.1, 0.2 m/s (indices 0-2), 5 deg 0, 0.1 m/s (3-4), sorted as the writer does.
std::vector<rtc_gait> small_library() {
  return {make_gait(0, 0), make_gait(0.1, 0), make_gait(0.2, 0), make_gait(0, kFive),
          make_gait(0.1, kFive)};
}

double weight_of(const rtc_gait_pick& p, int idx) {
  double w = 0;
  for (int k = 0; k < p.n; ++k)
    if (p.idx[k] == idx) w += p.w[k];
  return w;
}

double weight_sum(const rtc_gait_pick& p) {
  double w = 0;
  for (int k = 0; k < p.n; ++k) w += p.w[k];
  return w;
}

TEST(GaitSelectTest, OnLevelGroundUsesTheTwoLevelSpeedNeighboursOnly) {
  const auto lib = small_library();
  rtc_gait_pick p;
  EXPECT_EQ(rtc_gait_select(lib.data(), (int)lib.size(), 0.15, 0.0, &p), RTC_GAIT_SLOPE_OK);
  ASSERT_EQ(p.n, 2);
  EXPECT_NEAR(weight_of(p, 1), 0.5, 1e-12);
  EXPECT_NEAR(weight_of(p, 2), 0.5, 1e-12);
  EXPECT_EQ(p.slope_weight, 0.0);
  EXPECT_EQ(p.slope_tan, 0.0);
}

TEST(GaitSelectTest, HalfwayToTheSlopeFamilyMixesFourGaitsBilinearly) {
  const auto lib = small_library();
  rtc_gait_pick p;
  rtc_gait_select(lib.data(), (int)lib.size(), 0.025, 0.5 * kFive, &p);
  ASSERT_EQ(p.n, 4);
  EXPECT_NEAR(weight_of(p, 0), 0.5 * 0.75, 1e-12);
  EXPECT_NEAR(weight_of(p, 1), 0.5 * 0.25, 1e-12);
  EXPECT_NEAR(weight_of(p, 3), 0.5 * 0.75, 1e-12);
  EXPECT_NEAR(weight_of(p, 4), 0.5 * 0.25, 1e-12);
  EXPECT_NEAR(p.slope_weight, 0.5, 1e-12);
  EXPECT_NEAR(p.slope_tan, 0.5 * std::tan(kFive), 1e-12);
}

TEST(GaitSelectTest, ClampsTheSlopeWeightToTheLibrarySlopes) {
  const auto lib = small_library();
  rtc_gait_pick p;
  rtc_gait_select(lib.data(), (int)lib.size(), 0.1, 2 * kFive, &p);  // steeper: slope gaits
  ASSERT_EQ(p.n, 1);
  EXPECT_EQ(p.idx[0], 4);
  EXPECT_NEAR(p.slope_tan, std::tan(kFive), 1e-12);  // the shear adds the rest
  rtc_gait_select(lib.data(), (int)lib.size(), 0.1, -kFive, &p);  // downhill: level + shear
  ASSERT_EQ(p.n, 1);
  EXPECT_EQ(p.idx[0], 1);
  EXPECT_EQ(p.slope_tan, 0.0);
  rtc_gait_select(lib.data(), (int)lib.size(), NAN, NAN, &p);  // bad inputs: level, 0 m/s
  ASSERT_EQ(p.n, 1);
  EXPECT_EQ(p.idx[0], 0);
}

TEST(GaitSelectTest, FadesBackToLevelGaitsAboveTheSlopeFamilysFastestSpeed) {
  const auto lib = small_library();
  rtc_gait_pick p;
  rtc_gait_select(lib.data(), (int)lib.size(), 0.1 + 0.5 * RTC_GAIT_SLOPE_FADE_V, kFive, &p);
  EXPECT_NEAR(p.slope_weight, 0.5, 1e-12);
  EXPECT_NEAR(weight_of(p, 4), 0.5, 1e-12);  // the slope family clamped at its 0.1 m/s
  EXPECT_NEAR(weight_sum(p), 1.0, 1e-12);
  rtc_gait_select(lib.data(), (int)lib.size(), 0.1 + RTC_GAIT_SLOPE_FADE_V, kFive, &p);
  EXPECT_EQ(p.slope_weight, 0.0);
  EXPECT_EQ(weight_of(p, 3) + weight_of(p, 4), 0.0);
}

TEST(GaitSelectTest, FallsBackToLevelGaitsWhenTheSlopeFamilyIsBadOrMissing) {
  rtc_gait_pick p;
  std::vector<rtc_gait> lib = small_library();
  lib.resize(3);  // level only
  EXPECT_EQ(rtc_gait_select(lib.data(), (int)lib.size(), 0.1, kFive, &p), RTC_GAIT_SLOPE_NONE);
  EXPECT_EQ(p.slope_weight, 0.0);
  EXPECT_NEAR(weight_of(p, 1), 1.0, 1e-12);
  auto bad = [&](void (*spoil)(std::vector<rtc_gait>&), const char* what) {
    std::vector<rtc_gait> l = small_library();
    spoil(l);
    EXPECT_EQ(rtc_gait_select(l.data(), (int)l.size(), 0.1, kFive, &p), RTC_GAIT_SLOPE_REJECTED) << what;
    EXPECT_EQ(p.slope_weight, 0.0) << what;
    EXPECT_EQ(p.slope_tan, 0.0) << what;
    EXPECT_NEAR(weight_of(p, 1), 1.0, 1e-12) << what;
  };
  bad([](std::vector<rtc_gait>& l) { l[4].target_speed = 0; }, "speeds not increasing");
  bad([](std::vector<rtc_gait>& l) { l[3].step_time = 0; }, "zero step time");
  bad([](std::vector<rtc_gait>& l) { l[4].step_time = NAN; }, "NaN step time");
  bad([](std::vector<rtc_gait>& l) { l[3].slope = l[4].slope = 1.0; }, "beyond RTC_SLOPE_MAX");
}

// The slope gaits' positions are in the optimiser's world frame (z vertical, uphill +x),
// so they are already on the slope: the swing sole lands swing_x tan(slope) higher than
// the stance sole. That is why the controller shears only tan(measured) - slope_tan.
TEST(GaitLookupTest, SlopeGaitsAreAlreadyOnTheSlopeAndServedAtTheirSlope) {
  int n_slope = 0;
  for (int i = 0; i < RTC_GAIT_COUNT; ++i) {
    const rtc_gait& g = rtc_gaitlib_gaits[i];
    if (g.slope == 0) continue;
    ++n_slope;
    const int e = RTC_GAIT_NPHASE - 1;
    EXPECT_NEAR(g.swing_z[e], g.swing_x[e] * std::tan(g.slope), 1e-3) << i;
    EXPECT_NEAR(g.swing_z[0], g.swing_x[0] * std::tan(g.slope), 1e-3) << i;
    rtc_gait_sample s;
    EXPECT_EQ(rtc_gait_lookup(rtc_gaitlib_default(), g.target_speed, g.slope, 0.5, &s), RTC_GAIT_SLOPE_OK);
    EXPECT_DOUBLE_EQ(s.swing_z, g.swing_z[(RTC_GAIT_NPHASE - 1) / 2]) << i;
    EXPECT_DOUBLE_EQ(s.body_x, g.body_x[(RTC_GAIT_NPHASE - 1) / 2]) << i;
    EXPECT_NEAR(s.slope_tan, std::tan(g.slope), 1e-15);
  }
  if (n_slope == 0) GTEST_SKIP() << "SKIPPED: this gait library has no slope gaits";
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
    rtc_gait_generation_init(&g, rtc_gaitlib_default());
  }
  rtc_params p;
  rtc_gait_generation g;
};

TEST_F(GaitGenTest, FallsBackToTheStepTimeWithoutTouchdown) {
  const int n = (int)std::lround(rtc_gaitlib_gaits[0].step_time / p.dt);
  int k = 0;
  while (!rtc_gait_generation_step(&g, rtc_gaitlib_default(), &p, 0.0, 0.0, 0) && k < 10 * n) ++k;
  EXPECT_NEAR(k + 1, n, 1);
  EXPECT_EQ(g.stance, RTC_RIGHT);
  EXPECT_EQ(g.phase, 0.0);
}

TEST_F(GaitGenTest, SwitchesAtTouchdownAfterTheMinimumPhase) {
  while (g.phase < p.min_phase_touchdown - 0.05) ASSERT_EQ(rtc_gait_generation_step(&g, rtc_gaitlib_default(), &p, 0.0, 0.0, 0), 0);
  EXPECT_EQ(rtc_gait_generation_step(&g, rtc_gaitlib_default(), &p, 0.0, 0.0, 1), 0) << "touchdown too early must be ignored";
  while (g.phase < p.min_phase_touchdown) rtc_gait_generation_step(&g, rtc_gaitlib_default(), &p, 0.0, 0.0, 0);
  EXPECT_EQ(rtc_gait_generation_step(&g, rtc_gaitlib_default(), &p, 0.0, 0.0, 1), 1);
  EXPECT_EQ(g.stance, RTC_RIGHT);
  EXPECT_EQ(g.steps, 1);
}

}  // namespace
