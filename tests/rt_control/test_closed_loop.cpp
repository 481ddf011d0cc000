// The research risk, closed in-process: MuJoCo + rtc_core at 1 kHz. Ground-truth
// torso velocity stands in for the estimator (the core takes velocity as an input).
#include <gtest/gtest.h>

#include <cmath>

#include "gait_compare.hpp"
#include "mj_harness.hpp"

namespace {

rtc_test::Harness* make(const rtc_params& p) {
  auto* h = new rtc_test::Harness;
  std::string e = h->init(COSMOS_MODEL_DIR "/cosmos.xml", p);
  EXPECT_EQ(e, "");
  return h;
}

void expect_upright(const rtc_test::Stats& s, const char* what) {
  EXPECT_FALSE(s.fell) << what;
  EXPECT_GT(s.z_min, 0.50) << what;
  EXPECT_LT(s.z_max, 0.60) << what;
  EXPECT_LT(std::max(-s.roll_min, s.roll_max), 0.15) << what;
  // Walking, the torso pitches forward as the gait does (body_pitch up to 0.20 rad).
  EXPECT_LT(std::max(-s.pitch_min, s.pitch_max), 0.25) << what;
  EXPECT_EQ(s.faults, 0u) << what;
}

TEST(ClosedLoopTest, StandsTenSecondsThenStepsInPlaceTenSeconds) {
  rtc_params p;
  rtc_params_default(&p);
  std::unique_ptr<rtc_test::Harness> h(make(p));
  std::vector<rtc_test::Stats> st;
  h->run({{RTC_MODE_STAND, 10.0, 0.0}, {RTC_MODE_WALK, 10.0, 0.0}}, &st);
  ASSERT_EQ(st.size(), 2u);
  expect_upright(st[0], "stand");
  EXPECT_EQ(st[0].final_mode, RTC_MODE_STAND);
  expect_upright(st[1], "step in place");
  EXPECT_EQ(st[1].final_mode, RTC_MODE_WALK);
  EXPECT_GE(st[1].steps, 20) << "steps in 10 s";
  EXPECT_LT(std::fabs(st[1].x_final), 0.2) << "stepping in place stays in place";
}

TEST(ClosedLoopTest, StandsStepsAndWalksWithTheEstimatedVelocity) {
  rtc_params p;
  rtc_params_default(&p);
  std::unique_ptr<rtc_test::Harness> h(make(p));
  h->use_estimator = true;  // rtc_velest (InEKF) from IMU, joints and ankle F/T only
  std::vector<rtc_test::Stats> st;
  h->run({{RTC_MODE_STAND, 5.0, 0.0}, {RTC_MODE_WALK, 10.0, 0.0}, {RTC_MODE_WALK, 5.0, 0.2}}, &st);
  expect_upright(st[0], "stand");
  expect_upright(st[1], "step in place");
  EXPECT_GE(st[1].steps, 20);
  expect_upright(st[2], "walk 0.2 m/s");
  EXPECT_GT(st[2].x_final - st[1].x_final, 0.4) << "walked forward";
  EXPECT_LT(std::sqrt(h->v_err_sum2 / h->v_err_n), 0.03) << "estimator rms error, m/s";
}

// Push recovery depends on the gait phase the push lands in, so each push is tried at 10
// instants spread over two steps (0.06 s apart; the slow gaits' steps take ~0.3 s).
// Measured (rtc_sim_loop --push-x/--push-y --push-at, 2026-12-13, exact-Hessian library,
// stance sole levelled, feet up to 0.60 m apart): 5 and 10 N s forward survive at 10/10
// phases, 7.5 and 10 N s sideways at 10/10. The test asks 10/10 at 5 N s forward and 9/10
// at 7.5 N s sideways.
TEST(ClosedLoopTest, RecoversFromPushesWhileSteppingInPlaceAtMostPhases) {
  struct Case { int axis; double force_n; int min_survived; };
  for (const Case& c : {Case{0, 50.0, 10}, Case{1, 75.0, 9}}) {  // 0.1 s: 5 / 7.5 N s
    int survived = 0;
    for (int i = 0; i < 10; ++i) {
      rtc_params p;
      rtc_params_default(&p);
      std::unique_ptr<rtc_test::Harness> h(make(p));
      h->use_estimator = true;
      rtc_test::Phase step{RTC_MODE_WALK, 8.0, 0.0};
      step.push[c.axis] = c.force_n;
      step.push_at = 4.0 + 0.06 * i;
      step.push_for = 0.1;
      std::vector<rtc_test::Stats> st;
      h->run({{RTC_MODE_STAND, 1.0, 0.0}, step}, &st);
      if (!st[1].fell && st[1].faults == 0u) ++survived;
    }
    EXPECT_GE(survived, c.min_survived) << "axis " << c.axis << ", " << c.force_n * 0.1 << " N s";
  }
}

// Walking at 0.5 m/s (scenarios/variants/walk05_base.json's profile), a 20 N s forward
// push at each of 8 instants over a stride from 10 s. Measured (2026-12-25, estimator
// velocity): survived at 8 of 8 with the defaults, 1 of 8 with the foothold gain held at
// k_fp_v off the gait (k_fp_v_off = k_fp_v = 1.5). The test asks 7 of 8.
int forward_pushes_survived(double k_fp_v_off) {
  int survived = 0;
  for (int i = 0; i < 8; ++i) {
    rtc_params p;
    rtc_params_default(&p);
    p.k_fp_v_off = k_fp_v_off;
    std::unique_ptr<rtc_test::Harness> h(make(p));
    h->use_estimator = true;
    rtc_test::Phase walk{RTC_MODE_WALK, 14.0, 0.0};
    walk.profile = {{0, 0}, {2, 0}, {4, 0.5}, {14, 0.5}};
    walk.push[0] = 200.0;
    walk.push_at = 9.0 + 0.6 * i / 8;  // scenario time 10 s + i/8 of a stride, into the walk
    walk.push_for = 0.1;
    std::vector<rtc_test::Stats> st;
    h->run({{RTC_MODE_STAND, 1.0, 0.0}, walk}, &st);
    if (st.size() == 2u && !st[1].fell && st[1].faults == 0u) ++survived;
  }
  return survived;
}

TEST(ClosedLoopTest, RecoversFromAForwardPushWhileWalkingAtMostPhases) {
  rtc_params d;
  rtc_params_default(&d);
  EXPECT_GE(forward_pushes_survived(d.k_fp_v_off), 7) << "20 N s forward at 0.5 m/s, of 8 push times";
}

TEST(ClosedLoopTest, StandRequestWhileSteppingStandsAtTheNextTouchdown) {
  rtc_params p;
  rtc_params_default(&p);
  std::unique_ptr<rtc_test::Harness> h(make(p));
  std::vector<rtc_test::Stats> st;
  h->run({{RTC_MODE_STAND, 1.0, 0.0}, {RTC_MODE_WALK, 5.0, 0.0}, {RTC_MODE_STAND, 0.5, 0.0},
          {RTC_MODE_STAND, 3.0, 0.0}}, &st);
  EXPECT_LE(st[2].steps, 1) << "at most the step in progress is finished";
  EXPECT_EQ(st[2].final_mode, RTC_MODE_STAND);
  EXPECT_EQ(st[3].steps, 0);
  expect_upright(st[3], "standing again");
}

TEST(ClosedLoopTest, WalksForwardAtTheTargetSpeed) {
  rtc_params p;
  rtc_params_default(&p);
  std::unique_ptr<rtc_test::Harness> h(make(p));
  std::vector<rtc_test::Stats> st;
  h->run({{RTC_MODE_STAND, 1.0, 0.0}, {RTC_MODE_WALK, 2.0, 0.0}, {RTC_MODE_WALK, 10.0, 0.2}}, &st);
  expect_upright(st[2], "walk 0.2 m/s");
  EXPECT_GT(st[2].vx_mean, 0.15) << "mean forward speed over 10 s incl. the 1 s ramp";
  EXPECT_LT(st[2].vx_mean, 0.25);
}

// The velocity feedback removes the gait's steady speed error (paper 5.2.1). It has two
// terms: the lookup correction (k_v_gait, a slower gait when faster than commanded) and
// the speed integral on the foothold (k_v_int). Each is tested alone, with the other off,
// so the test fails when either is removed. Estimated velocity, as in the daemon; the mean
// torso speed over the last 3 s. Measured (2026-12-25): defaults 0.993; the lookup alone
// (k_v_int 0) 1.005; the integral alone (k_v_gait 0) 1.003 after 12 s at 1 m/s. With the
// integral's update removed from rtc.c the third reads 1.060; with the lookup correction
// removed the first two read 1.039 and 1.050.
double one_metre_per_second_speed(double k_v_gait, double k_v_int, double plateau_s) {
  rtc_params p;
  rtc_params_default(&p);
  p.k_v_gait = k_v_gait;
  p.k_v_int = k_v_int;
  // The foothold gain held at k_fp_v off the gait too, so that the two speed terms are
  // what differs: with the integral alone the 0 -> 1 m/s ramp overshoots, gait_trust
  // falls, and with k_fp_v_off's lower gain the torso tilts past the e-stop (measured).
  p.k_fp_v_off = p.k_fp_v;
  std::unique_ptr<rtc_test::Harness> h(make(p));
  h->use_estimator = true;
  std::vector<rtc_test::Stats> st;
  h->run({{RTC_MODE_STAND, 1.0, 0.0}, {RTC_MODE_WALK, 2.0, 0.0}, {RTC_MODE_WALK, plateau_s, 1.0},
          {RTC_MODE_WALK, 3.0, 1.0}}, &st);
  EXPECT_EQ(st.size(), 4u);
  if (st.size() != 4u) return 0.0;
  EXPECT_FALSE(st[3].fell);
  EXPECT_EQ(st[3].faults, 0u);
  EXPECT_GT(st[3].z_min, 0.50);
  return st[3].vx_mean;
}

TEST(ClosedLoopTest, WalksOneMetrePerSecondWithoutSteadySpeedError) {
  rtc_params d;
  rtc_params_default(&d);
  EXPECT_NEAR(one_metre_per_second_speed(d.k_v_gait, d.k_v_int, 7.0), 1.0, 0.03)
      << "defaults: mean torso speed over the last 3 s";
  EXPECT_NEAR(one_metre_per_second_speed(d.k_v_gait, 0.0, 7.0), 1.0, 0.03)
      << "the lookup correction alone (no speed integral)";
  EXPECT_NEAR(one_metre_per_second_speed(0.0, d.k_v_int, 12.0), 1.0, 0.03)
      << "the speed integral alone (no lookup correction), after 12 s at 1 m/s";
}

// Case 1's profile in process; the 1 m/s plateau against the looked-up gait (Fig. 13-14).
rtc_test::GaitCompare case1_plateau(int use_ff, bool* fell) {
  rtc_params p;
  rtc_params_default(&p);
  p.use_gait_tau_ff = use_ff;
  std::unique_ptr<rtc_test::Harness> h(make(p));
  h->use_estimator = true;
  std::vector<rtc_test::TickRecord> rec;
  rtc_test::record_ticks(h.get(), &rec);
  rtc_test::Phase walk{RTC_MODE_WALK, 19.0, 0.0};
  walk.profile = {{0, 0}, {2, 0}, {7, 1}, {11, 1}, {16, 0}, {19, 0}};
  std::vector<rtc_test::Stats> st;
  h->run({{RTC_MODE_STAND, 1.0, 0.0}, walk}, &st);
  *fell = st[1].fell || st[1].faults != 0u;
  return rtc_test::compare_to_gait(h->controller()->lib, rec, 8.0, 12.0, 1.0);
}

// The controller plays the looked-up gait: its torso height and its torques as
// feed-forward. Measured (2026-12-22, estimator velocity, rtc_sim_loop --case1 --estimator):
// rms sim - gait CoG vx 0.017 m/s, CoG z 0.0027 m, knee torque 4.45 N m, steps 0.348 /
// 0.348 s. The CoG targets are issue 14's for Figs. 13-14 (<= 0.03 m/s, <= 0.005 m).
TEST(ClosedLoopTest, PlaysTheGaitsHeightAndTorqueAtOneMetrePerSecond) {
  bool fell = true, fell_noff = true;
  const rtc_test::GaitCompare ff = case1_plateau(1, &fell);
  ASSERT_FALSE(fell);
  ASSERT_TRUE(ff.ok);
  EXPECT_LT(ff.rms_height, 0.015) << "torso height above the stance sole - gait body_z, rms, m";
  EXPECT_LT(ff.rms_cog_z, 0.005) << "CoG z - gait com_z, rms, m";
  EXPECT_LT(ff.rms_cog_vx, 0.03) << "CoG vx - gait CoG vx, rms, m/s";
  EXPECT_LT(std::fabs(ff.step_time_left - ff.step_time_right), 0.005) << "left and right steps alike";
  // Fig. 14's knee torque: a ringing swing leg (the gait's rates sampled as a staircase,
  // or the swinging foot's own inertia counted as support) puts it above 9 N m.
  EXPECT_LT(ff.rms_knee_tau, 8.0) << "knee torque - gait knee torque, rms, N m";
  const rtc_test::GaitCompare noff = case1_plateau(0, &fell_noff);
  EXPECT_TRUE(fell_noff || !noff.ok || noff.rms_knee_tau > ff.rms_knee_tau + 2.0)
      << "without feed-forward: knee torque rms " << noff.rms_knee_tau << " vs " << ff.rms_knee_tau;
}

}  // namespace
