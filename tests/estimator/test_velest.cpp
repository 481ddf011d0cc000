// The daemon's velocity input (rtc_velest): the baseline's stance-leg velocity J qd
// against a finite difference of the exported tree's forward kinematics, and the
// baseline's hold on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

extern "C" {
#include "rtc_gaitlib.h"
#include "rtc_velest.h"
}

namespace {

// Torso at rest, level, IMU reading gravity; the left foot loaded, the right free.
rtc_sensors packet(const double q[RTC_NJ], const double qd[RTC_NJ], int64_t t_us) {
  rtc_sensors s{};
  s.t_us = t_us;
  std::memcpy(s.q, q, sizeof s.q);
  std::memcpy(s.qd, qd, sizeof s.qd);
  s.imu_quat[0] = 1.0;
  s.imu_accel[2] = 9.81;
  s.ankle_force[0][2] = -150.0;  // force on the foot from the shank: ground pushes up
  return s;
}

// Left sole site in the world frame for a torso at the origin with identity attitude.
void left_sole(const double q[RTC_NJ], double out[3]) {
  static rtc_tree_state ts;
  const rtc_robot_params *rp = rtc_robot();
  const double zero[3] = {0, 0, 0}, unit[4] = {1, 0, 0, 0};
  rtc_tree_fk(rp, zero, unit, q, &ts);
  rtc_tree_site_pos(&ts, &rp->sole[0], out);
}

TEST(VelestBaselineTest, StanceLegVelocityMatchesFiniteDifferenceOfTreeKinematics) {
  static rtc_velest e;
  ASSERT_EQ(rtc_velest_init(&e, rtc_robot()), 0);
  const rtc_robot_params *rp = rtc_robot();
  double q[RTC_NJ] = {0}, qd[RTC_NJ] = {0};
  for (int leg = 0; leg < 2; ++leg)
    for (int k = 0; k < 3; ++k) q[5 * leg + 2 + k] = rp->stand_sagittal[k];
  // Every left-leg joint moves, so each hinge's term is exercised.
  const double rate[5] = {0.3, -0.2, 0.5, -0.7, 0.4};
  for (int j = 0; j < 5; ++j) qd[j] = rate[j];
  double v[3];
  for (int k = 0; k < 20; ++k) {  // the detector needs its debounce ticks
    const rtc_sensors s = packet(q, qd, 1000 * (k + 1));
    ASSERT_EQ(rtc_velest_step(&e, &s, s.t_us, v), 0);
  }
  ASSERT_TRUE(e.contact[0]);
  ASSERT_FALSE(e.contact[1]);
  // The foot is fixed, so the torso moves at minus the foot's velocity relative to it.
  // World = IMU frame here (imu_quat = 1), so a torso-frame vector d reads Rs^T d, Rs the
  // IMU site's orientation in the torso.
  double Rs[9];
  rtc_quat_to_mat(rp->imu.quat, Rs);
  const double h = 1e-6;
  double qp[RTC_NJ], qm[RTC_NJ], pp[3], pm[3];
  for (int j = 0; j < RTC_NJ; ++j) qp[j] = q[j] + h * qd[j], qm[j] = q[j] - h * qd[j];
  left_sole(qp, pp);
  left_sole(qm, pm);
  double dp[3], expect[3];
  for (int a = 0; a < 3; ++a) dp[a] = -(pp[a] - pm[a]) / (2 * h);
  rtc_mat_tvec(Rs, dp, expect);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(e.base.v_raw[a], expect[a], 1e-6) << "axis " << a;
  EXPECT_GT(std::fabs(e.base.v_raw[0]) + std::fabs(e.base.v_raw[2]), 0.05);  // not trivially 0
}

TEST(VelestBaselineTest, ZeroBeforeAnyStanceAndHeldOnNonFinitePacket) {
  static rtc_velest e;
  ASSERT_EQ(rtc_velest_init(&e, rtc_robot()), 0);
  const rtc_robot_params *rp = rtc_robot();
  double q[RTC_NJ] = {0}, qd[RTC_NJ] = {0};
  for (int k = 0; k < 3; ++k) q[2 + k] = q[7 + k] = rp->stand_sagittal[k];
  qd[3] = 0.5;
  rtc_sensors s = packet(q, qd, 1000);
  s.ankle_force[0][2] = 0.0;  // no load: no stance, no baseline yet
  double v[3];
  ASSERT_EQ(rtc_velest_step(&e, &s, s.t_us, v), 0);
  for (double b : e.v_baseline) EXPECT_EQ(b, 0.0);
  for (int k = 0; k < 20; ++k) {
    s = packet(q, qd, 2000 + 1000 * k);
    ASSERT_EQ(rtc_velest_step(&e, &s, s.t_us, v), 0);
  }
  double held[3];
  std::memcpy(held, e.v_baseline, sizeof held);
  EXPECT_GT(std::fabs(held[0]) + std::fabs(held[2]), 0.01);
  s = packet(q, qd, 30000);
  s.imu_gyro[1] = NAN;
  EXPECT_EQ(rtc_velest_step(&e, &s, s.t_us, v), -1);
  EXPECT_TRUE(std::isnan(v[0]));
  for (int a = 0; a < 3; ++a) EXPECT_EQ(e.v_baseline[a], held[a]);
}

}  // namespace
