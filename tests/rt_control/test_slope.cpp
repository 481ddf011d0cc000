// Slope handling (rt_control/core/src/slope.c), closed in-process: MuJoCo with the floor
// tilted as sim_bridge --slope tilts it (gravity vertical), rtc_core at 1 kHz. The
// controller gets no slope input: it measures the slope from its loaded feet.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "mj_harness.hpp"
#include "mj_slope.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;

std::unique_ptr<rtc_test::Harness> on_slope(double slope_deg, bool estimator) {
  rtc_params p;
  rtc_params_default(&p);
  std::unique_ptr<rtc_test::Harness> h(new rtc_test::Harness);
  EXPECT_EQ(h->init(COSMOS_MODEL_DIR "/cosmos.xml", p), "");
  EXPECT_TRUE(rtc_test::tilt_floor(h->model(), h->data(), slope_deg * kDeg));
  h->use_estimator = estimator;
  return h;
}

// Torso origin above the tilted floor, measured vertically, m.
double torso_height(const rtc_test::Harness& h, double slope_deg) {
  const mjData* d = const_cast<rtc_test::Harness&>(h).data();
  return d->qpos[2] - d->qpos[0] * std::tan(slope_deg * kDeg);
}

// The walking torso height the controller asks for at speed v: the gait's torso height
// above the stance sole (the library's, mixed between speeds as the controller looks it
// up), averaged over the step, m. The shear keeps it vertical above the floor under the
// torso. On a slope the lookup mixes in the slope gaits, whose torso height is above the
// stance sole, not the floor under the torso: that floor is body_x * slope_tan higher
// (the sheared level gaits have slope_tan 0).
double nominal_walk_height(double v, double slope_rad) {
  double sum = 0;
  const int n = 101;
  for (int k = 0; k < n; ++k) {
    rtc_gait_sample g;
    rtc_gait_lookup(rtc_gaitlib_default(), v, slope_rad, double(k) / (n - 1), &g);
    sum += g.body_z - g.body_x * g.slope_tan;
  }
  return sum / n;
}

// Mean torso origin height above the tilted floor over a phase, m.
double mean_torso_height(const rtc_test::Stats& s, double slope_deg) {
  return s.z_mean - s.x_mean * std::tan(slope_deg * kDeg);
}

void expect_upright(const rtc_test::Stats& s, const char* what) {
  EXPECT_FALSE(s.fell) << what;
  EXPECT_EQ(s.faults, 0u) << what;
  EXPECT_LT(std::max(-s.roll_min, s.roll_max), 0.15) << what;
  // Walking, the torso pitches forward as the gait does (body_pitch up to 0.20 rad).
  EXPECT_LT(std::max(-s.pitch_min, s.pitch_max), 0.25) << what;
}

// One sensor packet of the robot standing upright with both soles loaded, the ankles
// pitched by -sole_pitch (toe up for a positive pitch) and the CoP `cop` m ahead of the
// sole centres.
rtc_sensors standing(double sole_pitch, double cop) {
  const rtc_robot_params* rp = rtc_robot();
  rtc_sensors s{};
  s.imu_quat[0] = 1;
  s.imu_accel[2] = rp->gravity;
  for (int l = 0; l < 2; ++l) {
    for (int k = 0; k < 3; ++k) s.q[5 * l + 2 + k] = rp->stand_sagittal[k];
    s.q[5 * l + 4] -= sole_pitch;
    const double load = 0.5 * rp->total_mass * rp->gravity;
    const double ahead = rp->sole[l].pos[0] - rp->ankle_ft[l].pos[0] + cop;
    s.ankle_force[l][2] = -load;  // on the foot from the shank
    s.ankle_torque[l][1] = load * ahead;
  }
  return s;
}

void tick(rtc_controller* c, const rtc_sensors& s0, int n) {
  rtc_request r{RTC_MODE_IDLE, 0, 0};
  rtc_output o;
  for (int k = 0; k < n; ++k) {
    rtc_sensors s = s0;
    s.t_us = c->ticks * 1000;
    rtc_step(c, &r, &s, s.t_us, &o);
  }
}

TEST(SlopeTest, MeasuresTheSolePitchOnlyWhileTheFootIsLoadedAndFlat) {
  rtc_params p;
  rtc_params_default(&p);
  rtc_controller c;
  ASSERT_EQ(rtc_init(&c, rtc_robot(), rtc_gaitlib_default(), &p), 0);
  tick(&c, standing(0.0, 0.0), 1);
  EXPECT_NEAR(c.slope.est, 0.0, 1e-9) << "first tick taken as is";
  tick(&c, standing(0.1, 0.035), 3000);  // CoP 35 mm ahead: the foot tips on its toe edge
  EXPECT_NEAR(c.slope.est, 0.0, 1e-9) << "a tipping foot is ignored";
  EXPECT_NEAR(c.slope.cop_x[0], 0.035, 1e-9);
  tick(&c, standing(0.1, 0.0), 3000);  // flat, centred: 6 time constants
  EXPECT_NEAR(c.slope.est, 0.1, 0.1 * std::exp(-5.0)) << "a flat loaded foot is followed";
  EXPECT_NEAR(c.slope.tan, std::tan(c.slope.est), 1e-12);
  rtc_sensors unloaded = standing(0.3, 0.0);
  for (int l = 0; l < 2; ++l) unloaded.ankle_force[l][2] = -10;  // a light touch only
  const double before = c.slope.est;
  tick(&c, unloaded, 1000);
  EXPECT_EQ(c.slope.est, before) << "unloaded feet are ignored";
}

TEST(SlopeTest, ANonFiniteSensorPacketOnAResetTickLeavesTheEstimateFinite) {
  rtc_params p;
  rtc_params_default(&p);
  rtc_controller c;
  ASSERT_EQ(rtc_init(&c, rtc_robot(), rtc_gaitlib_default(), &p), 0);
  tick(&c, standing(0.05, 0.0), 10);
  const double before = c.slope.est;
  rtc_sensors bad = standing(0.05, 0.0);
  bad.imu_quat[0] = NAN;  // the sole pitch is NaN while the feet are loaded and centred
  bad.t_us = c.ticks * 1000;
  rtc_request reset{RTC_MODE_RESET, 0, 0};
  rtc_output o;
  rtc_step(&c, &reset, &bad, bad.t_us, &o);
  EXPECT_EQ(c.slope.est, before);
  EXPECT_TRUE(std::isfinite(c.slope.tan));
}

TEST(SlopeTest, StandsTenSecondsUprightOnLevelTwoAndFiveDegrees) {
  for (double deg : {0.0, 2.0, 5.0, -5.0}) {
    auto h = on_slope(deg, false);
    std::vector<rtc_test::Stats> st;
    h->run({{RTC_MODE_STAND, 10.0, 0.0}}, &st);
    expect_upright(st[0], "stand");
    EXPECT_EQ(st[0].final_mode, RTC_MODE_STAND) << deg << " deg";
    // Torso upright to 1 deg once settled, whatever the floor does.
    EXPECT_LT(std::max(-st[0].pitch_min, st[0].pitch_max), 1.0 * kDeg) << deg << " deg";
    EXPECT_NEAR(torso_height(*h, deg), h->controller()->p.stand_height, 0.005) << deg << " deg";
    EXPECT_NEAR(h->controller()->slope.est, deg * kDeg, 0.2 * kDeg) << "measured slope";
  }
}

TEST(SlopeTest, StepsInPlaceOnFiveDegrees) {
  auto h = on_slope(5.0, true);
  std::vector<rtc_test::Stats> st;
  h->run({{RTC_MODE_STAND, 1.0, 0.0}, {RTC_MODE_WALK, 8.0, 0.0}}, &st);
  expect_upright(st[1], "step in place on 5 deg");
  EXPECT_EQ(st[1].final_mode, RTC_MODE_WALK);
  EXPECT_GE(st[1].steps, 15);
  // 0.196-0.202 m in these 8 s with the library's torso band (k_swing_ground 0 or 1,
  // k_v_gait 0.2 or 1, measured 2026-12-22); walking off would be metres.
  EXPECT_LT(std::fabs(st[1].x_final), 0.25) << "stepping in place stays in place";
  EXPECT_NEAR(h->controller()->slope.est, 5.0 * kDeg, 0.5 * kDeg) << "measured while stepping";
}

TEST(SlopeTest, WalksUpFiveDegreesAtTwentyAndFortyCentimetresPerSecond) {
  for (double v : {0.2, 0.4}) {
    auto h = on_slope(5.0, true);  // velocity from the InEKF
    std::vector<rtc_test::Stats> st;
    h->run({{RTC_MODE_STAND, 1.0, 0.0}, {RTC_MODE_WALK, 2.0, 0.0}, {RTC_MODE_WALK, 10.0, v},
            {RTC_MODE_WALK, 5.0, v}}, &st);
    expect_upright(st[2], v < 0.3 ? "walk up 5 deg at 0.2 m/s" : "walk up 5 deg at 0.4 m/s");
    // Mean over the first 10 s, incl. the ramp at v_accel_max (1-2 s) and the speed
    // integral's settling (optimised library: 0.4 m/s up 5 deg averages 0.75 v here,
    // the bootstrap gaits 0.8 v); then the steady speed over the next 5 s.
    EXPECT_GT(st[2].vx_mean, 0.7 * v) << v;
    EXPECT_LT(st[2].vx_mean, 1.1 * v) << v;
    expect_upright(st[3], "keeps walking up 5 deg");
    EXPECT_NEAR(st[3].vx_mean, v, 0.1 * v) << "steady speed, " << v;
    // Mean over the last 5 s, against the gait's own height (the height at one instant
    // swings +-5 mm with the step phase, and a constant would hold for one library
    // only). The torso rides under the commanded height: 4 mm on
    // level ground, 6 / 10 mm up 5 deg at 0.2 / 0.4 m/s (both libraries), the leg PD under
    // the load; falling behind the floor would be 0.17 m over these 5 s at 0.4 m/s.
    EXPECT_NEAR(mean_torso_height(st[3], 5.0), nominal_walk_height(v, h->controller()->slope.est), 0.015)
        << "climbed with the floor, " << v;
    EXPECT_NEAR(h->controller()->slope.est, 5.0 * kDeg, 0.3 * kDeg) << "measured while walking";
  }
}

}  // namespace
