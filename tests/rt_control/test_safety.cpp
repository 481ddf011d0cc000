// Safety behaviour of the core: modes, latched faults, safe output on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

extern "C" {
#include "rtc/rtc.h"
#include "rtc_gaitlib.h"
}

namespace {

class SafetyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rtc_params_default(&p);
    ASSERT_EQ(rtc_init(&c, rtc_robot(), rtc_gaitlib_default(), &p), 0);
    // Standing pose, upright, both feet loaded, fresh timestamp.
    s = rtc_sensors{};
    const rtc_robot_params* rp = rtc_robot();
    for (int l = 0; l < 2; ++l)
      for (int k = 0; k < 3; ++k) s.q[5 * l + 2 + k] = rp->stand_sagittal[k];
    s.imu_quat[0] = 1;
    s.ankle_force[0][2] = s.ankle_force[1][2] = -130;
    s.t_us = now;
  }
  void tick(int mode, int n = 1) {
    rtc_request r{mode, 0.0, 0.0};
    for (int i = 0; i < n; ++i) {
      now += 1000;
      s.t_us = fresh ? now : s.t_us;
      rtc_step(&c, &r, &s, now, &o);
    }
  }
  void expect_safe_output() {
    for (int j = 0; j < RTC_NJ; ++j) {
      EXPECT_EQ(o.tau_ff[j], 0.0) << "joint " << j;
      EXPECT_EQ(o.kp[j], 0.0);
      EXPECT_GT(o.kd[j], 0.0);
      EXPECT_TRUE(std::isfinite(o.q_des[j]));
      EXPECT_TRUE(std::isfinite(o.qd_des[j]));
    }
  }
  rtc_params p;
  static rtc_controller c;
  rtc_sensors s;
  rtc_output o{};
  int64_t now = 1000000;
  bool fresh = true;
};
rtc_controller SafetyTest::c;

TEST_F(SafetyTest, IdleOutputsOnlyDamping) {
  tick(RTC_MODE_IDLE);
  EXPECT_EQ(o.mode, RTC_MODE_IDLE);
  expect_safe_output();
}

TEST_F(SafetyTest, StandOutputsFiniteClampedTorque) {
  tick(RTC_MODE_STAND, 10);
  EXPECT_EQ(o.mode, RTC_MODE_STAND);
  EXPECT_EQ(o.faults, 0u);
  double sum = 0;
  for (int j = 0; j < RTC_NJ; ++j) {
    EXPECT_TRUE(std::isfinite(o.tau_ff[j]));
    EXPECT_LE(std::fabs(o.tau_ff[j]), rtc_robot()->tau_max);
    sum += std::fabs(o.tau_ff[j]);
  }
  EXPECT_GT(sum, 10.0) << "standing must hold the body up";
}

TEST_F(SafetyTest, StaleSensorDataSwitchesToDampingAndLatches) {
  tick(RTC_MODE_STAND, 5);
  fresh = false;
  tick(RTC_MODE_STAND, 6);  // 6 ms old > 5 ms
  EXPECT_TRUE(o.faults & RTC_FAULT_STALE_SENSOR);
  EXPECT_EQ(o.mode, RTC_MODE_IDLE);
  expect_safe_output();
  fresh = true;
  tick(RTC_MODE_STAND, 5);
  EXPECT_TRUE(o.faults & RTC_FAULT_STALE_SENSOR) << "faults latch until reset";
  EXPECT_EQ(o.mode, RTC_MODE_IDLE);
  tick(RTC_MODE_RESET);
  tick(RTC_MODE_STAND);
  EXPECT_EQ(o.faults, 0u);
  EXPECT_EQ(o.mode, RTC_MODE_STAND);
}

TEST_F(SafetyTest, StaleThresholdIsConfigurable) {
  p.stale_us = 20000;
  ASSERT_EQ(rtc_init(&c, rtc_robot(), rtc_gaitlib_default(), &p), 0);
  tick(RTC_MODE_STAND);
  fresh = false;
  tick(RTC_MODE_STAND, 10);
  EXPECT_EQ(o.faults, 0u);
  tick(RTC_MODE_STAND, 11);
  EXPECT_TRUE(o.faults & RTC_FAULT_STALE_SENSOR);
}

TEST_F(SafetyTest, NanJointPositionGivesSafeOutputAndFault) {
  tick(RTC_MODE_STAND, 3);
  s.q[3] = std::numeric_limits<double>::quiet_NaN();
  tick(RTC_MODE_STAND);
  EXPECT_TRUE(o.faults & RTC_FAULT_NONFINITE);
  expect_safe_output();
}

TEST_F(SafetyTest, InfiniteVelocityInputGivesSafeOutputAndFault) {
  s.v_world[0] = std::numeric_limits<double>::infinity();
  tick(RTC_MODE_WALK);
  EXPECT_TRUE(o.faults & RTC_FAULT_NONFINITE);
  expect_safe_output();
}

TEST_F(SafetyTest, NanInRequestGivesSafeOutputAndFault) {
  rtc_request r{RTC_MODE_WALK, std::numeric_limits<double>::quiet_NaN(), 0.0};
  now += 1000;
  s.t_us = now;
  rtc_step(&c, &r, &s, now, &o);
  EXPECT_TRUE(o.faults & RTC_FAULT_NONFINITE);
  expect_safe_output();
}

TEST_F(SafetyTest, JointBeyondItsRangeFaultsToDamping) {
  tick(RTC_MODE_STAND);
  s.q[3] = rtc_robot()->q_min[3] - 0.2;  // knee hyperextended
  tick(RTC_MODE_STAND);
  EXPECT_TRUE(o.faults & RTC_FAULT_JOINT_LIMIT);
  EXPECT_EQ(o.mode, RTC_MODE_IDLE);
  expect_safe_output();
}

TEST_F(SafetyTest, TorqueSaturatedTooLongLatchesFault) {
  s.q[3] = s.q[8] = 2.3;  // knees far from the stand target: the PD saturates
  tick(RTC_MODE_STAND, 5);
  EXPECT_EQ(o.faults, 0u);
  for (int j = 0; j < RTC_NJ; ++j) EXPECT_LE(std::fabs(o.tau_ff[j]), rtc_robot()->tau_max);
  tick(RTC_MODE_STAND, p.torque_sat_ticks);
  EXPECT_TRUE(o.faults & RTC_FAULT_TORQUE_LIMIT);
  EXPECT_EQ(o.mode, RTC_MODE_IDLE);
}

TEST_F(SafetyTest, TooMuchTorsoTiltEstops) {
  tick(RTC_MODE_STAND);
  const double a = 0.5 * (p.tilt_estop + 0.1);
  s.imu_quat[0] = std::cos(a), s.imu_quat[1] = std::sin(a);  // rolled
  tick(RTC_MODE_STAND);
  EXPECT_TRUE(o.faults & RTC_FAULT_TILT);
  EXPECT_EQ(o.mode, RTC_MODE_ESTOP);
  expect_safe_output();
}

TEST_F(SafetyTest, EstopLatchesUntilAnExplicitReset) {
  tick(RTC_MODE_STAND);
  tick(RTC_MODE_ESTOP);
  EXPECT_EQ(o.mode, RTC_MODE_ESTOP);
  tick(RTC_MODE_STAND, 10);
  EXPECT_EQ(o.mode, RTC_MODE_ESTOP);
  tick(RTC_MODE_WALK, 10);
  EXPECT_EQ(o.mode, RTC_MODE_ESTOP);
  expect_safe_output();
  tick(RTC_MODE_RESET);
  EXPECT_EQ(o.mode, RTC_MODE_IDLE);
  EXPECT_EQ(o.faults, 0u);
  tick(RTC_MODE_STAND);
  EXPECT_EQ(o.mode, RTC_MODE_STAND);
}

TEST_F(SafetyTest, UnknownModeIsFlaggedAndIgnored) {
  tick(RTC_MODE_STAND);
  tick(42);
  EXPECT_TRUE(o.faults & RTC_FAULT_BAD_REQUEST);
}

TEST(RtcInitTest, RejectsNullAndBadParameters) {
  static rtc_controller c;
  rtc_params p;
  rtc_params_default(&p);
  EXPECT_EQ(rtc_init(nullptr, rtc_robot(), rtc_gaitlib_default(), &p), -1);
  EXPECT_EQ(rtc_init(&c, rtc_robot(), rtc_gaitlib_default(), nullptr), -1);
  EXPECT_EQ(rtc_init(&c, nullptr, rtc_gaitlib_default(), &p), -1);
  EXPECT_EQ(rtc_init(&c, rtc_robot(), nullptr, &p), -1);
  const rtc_gaitlib empty = {rtc_gaitlib_default()->gaits, 0};
  EXPECT_EQ(rtc_init(&c, rtc_robot(), &empty, &p), -1);
  p.dt = 0;
  EXPECT_EQ(rtc_init(&c, rtc_robot(), rtc_gaitlib_default(), &p), -1);
}

}  // namespace
