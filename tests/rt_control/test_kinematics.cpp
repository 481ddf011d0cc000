// Kinematic tree, gravity compensation and leg IK of rtc_core against MuJoCo.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

extern "C" {
#include "rtc/rtc.h"
#include "rtc_gaitlib.h"
}

namespace {

class KinematicsVsMujoco : public ::testing::Test {
 protected:
  void SetUp() override {
    char err[1000];
    m = mj_loadXML(COSMOS_MODEL_DIR "/cosmos.xml", nullptr, err, sizeof err);
    ASSERT_NE(m, nullptr) << err;
    d = mj_makeData(m);
  }
  void TearDown() override {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  // Random torso pose and joints inside their ranges; qvel = 0.
  void random_pose(std::mt19937& g) {
    std::uniform_real_distribution<double> u(-1, 1);
    const rtc_robot_params* rp = rtc_robot();
    d->qpos[0] = 0.3 * u(g), d->qpos[1] = 0.3 * u(g), d->qpos[2] = 0.5 + 0.1 * u(g);
    double q[4] = {1 + 0.3 * u(g), 0.3 * u(g), 0.3 * u(g), 0.3 * u(g)};
    mju_normalize4(q);
    for (int i = 0; i < 4; ++i) d->qpos[3 + i] = q[i];
    for (int j = 0; j < RTC_NJ; ++j) {
      double lo = rp->q_min[j], hi = rp->q_max[j];
      d->qpos[7 + j] = lo + (hi - lo) * 0.5 * (1 + u(g));
    }
    mju_zero(d->qvel, m->nv);
    mj_forward(m, d);
  }
  void fk(rtc_tree_state* ts) { rtc_tree_fk(rtc_robot(), d->qpos, d->qpos + 3, d->qpos + 7, ts); }
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

void expect_near3(const double* a, const double* b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "component " << i;
}

TEST_F(KinematicsVsMujoco, SitePositionsMatchMujocoAtRandomPoses) {
  std::mt19937 g(1);
  const rtc_robot_params* rp = rtc_robot();
  const char* names[] = {"imu", "l_ankle_ft", "r_ankle_ft", "l_sole", "r_sole"};
  const rtc_site_params* sites[] = {&rp->imu, &rp->ankle_ft[0], &rp->ankle_ft[1], &rp->sole[0],
                                    &rp->sole[1]};
  for (int trial = 0; trial < 50; ++trial) {
    random_pose(g);
    rtc_tree_state ts;
    fk(&ts);
    for (int s = 0; s < 5; ++s) {
      double p[3];
      rtc_tree_site_pos(&ts, sites[s], p);
      expect_near3(p, d->site_xpos + 3 * mj_name2id(m, mjOBJ_SITE, names[s]), 1e-12);
    }
    for (int b = 0; b < RTC_NBODY; ++b) expect_near3(ts.p[b], d->xpos + 3 * (b + 1), 1e-12);
    double com[3];
    rtc_tree_com(rp, &ts, com);
    expect_near3(com, d->subtree_com + 3, 1e-12);
  }
}

TEST_F(KinematicsVsMujoco, GravityCompensationMatchesQfrcBiasAtRandomPoses) {
  std::mt19937 g(2);
  double worst = 0;
  for (int trial = 0; trial < 100; ++trial) {
    random_pose(g);
    rtc_tree_state ts;
    fk(&ts);
    double tau[RTC_NJ];
    rtc_tree_gravity(rtc_robot(), &ts, tau);
    for (int j = 0; j < RTC_NJ; ++j) {
      EXPECT_NEAR(tau[j], d->qfrc_bias[6 + j], 1e-6) << "joint " << j;
      worst = std::fmax(worst, std::fabs(tau[j] - d->qfrc_bias[6 + j]));
    }
  }
  RecordProperty("max_abs_error_Nm", std::to_string(worst));
}

TEST_F(KinematicsVsMujoco, PointForceTorquesMatchMujocoJacobianTranspose) {
  std::mt19937 g(3);
  int sole = mj_name2id(m, mjOBJ_SITE, "l_sole");
  std::vector<double> jacp(3 * m->nv);
  for (int trial = 0; trial < 20; ++trial) {
    random_pose(g);
    rtc_tree_state ts;
    fk(&ts);
    double p[3], f[3] = {3.0, -2.0, 250.0}, tau[RTC_NJ] = {0};
    rtc_tree_site_pos(&ts, &rtc_robot()->sole[0], p);
    rtc_tree_add_point_force(rtc_robot(), &ts, rtc_robot()->sole[0].body, p, f, tau);
    mj_jacSite(m, d, jacp.data(), nullptr, sole);
    for (int j = 0; j < RTC_NJ; ++j) {
      double want = 0;
      for (int k = 0; k < 3; ++k) want += jacp[k * m->nv + 6 + j] * f[k];
      EXPECT_NEAR(tau[j], want, 1e-9);
    }
  }
}

TEST(LegIkTest, RoundTripThroughForwardKinematicsIsExact) {
  rtc_leg_geom lg;
  rtc_leg_geom_from_robot(rtc_robot(), &lg);
  std::mt19937 g(4);
  std::uniform_real_distribution<double> hip(-1.5, 0.8), knee(0.05, 2.3), ank(-1.0, 0.9);
  for (int trial = 0; trial < 1000; ++trial) {
    double q[3] = {hip(g), knee(g), ank(g)}, a[2], fp, q2[3];
    rtc_leg_fk(&lg, q, a, &fp);
    ASSERT_EQ(rtc_leg_ik(&lg, a, fp, q2), 0);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(q2[i], q[i], 1e-9);
  }
}

TEST(LegIkTest, OutOfReachTargetIsFlaggedAndStaysFinite) {
  rtc_leg_geom lg;
  rtc_leg_geom_from_robot(rtc_robot(), &lg);
  double a[2] = {0.0, -2.0}, q[3];
  EXPECT_EQ(rtc_leg_ik(&lg, a, 0.0, q), 1);
  for (double v : q) EXPECT_TRUE(std::isfinite(v));
}

TEST(LegIkTest, JointRatesMatchFiniteDifferences) {
  rtc_leg_geom lg;
  rtc_leg_geom_from_robot(rtc_robot(), &lg);
  const double q[3] = {-0.4, 0.8, -0.4}, v[2] = {0.3, -0.2}, h = 1e-6;
  double qd[3], a[2], fp, q2[3];
  ASSERT_EQ(rtc_leg_ik_vel(&lg, q, v, 0.5, qd), 0);
  rtc_leg_fk(&lg, q, a, &fp);
  double a2[2] = {a[0] + v[0] * h, a[1] + v[1] * h};
  rtc_leg_ik(&lg, a2, fp + 0.5 * h, q2);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((q2[i] - q[i]) / h, qd[i], 1e-5);
}

// A controller and a measurement of an upright torso (identity attitude, level).
int init_upright(rtc_controller* c, const rtc_params& p, rtc_measurement* m) {
  if (rtc_init(c, rtc_robot(), rtc_gaitlib_default(), &p) != 0) return -1;
  *m = rtc_measurement{};
  const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) m->tree.R[0][i] = I[i];
  return 0;
}

// The 3-D leg targets (hip roll + sagittal IK) put the sole exactly where asked in MuJoCo.
TEST_F(KinematicsVsMujoco, LegTargetsPlaceTheSoleWhereAskedInMujoco) {
  rtc_params p;
  rtc_params_default(&p);
  static rtc_controller c;
  static rtc_measurement me;
  ASSERT_EQ(init_upright(&c, p, &me), 0);
  const double targets[3][3] = {{0.05, 0.10, -0.50}, {-0.08, 0.02, -0.45}, {0.0, 0.16, -0.53}};
  const char* sole[2] = {"l_sole", "r_sole"};
  for (int leg = 0; leg < 2; ++leg)
    for (const auto& t0 : targets) {
      double t[3] = {t0[0], leg ? -t0[1] : t0[1], t0[2]}, v[3] = {0, 0, 0}, q5[5], qd5[5];
      rtc_leg_targets(&c, &me, leg, t, v, q5, qd5);
      mj_resetData(m, d);
      for (int k = 0; k < 5; ++k) d->qpos[7 + 5 * leg + k] = q5[k];
      mj_kinematics(m, d);
      const double* s = d->site_xpos + 3 * mj_name2id(m, mjOBJ_SITE, sole[leg]);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[i] - d->xpos[3 + i], t[i], 1e-9);
      EXPECT_NEAR(q5[2] + q5[3] + q5[4], 0.0, 1e-12);  // sole flat
    }
}

// A trailing swing foot high behind the hip asks for more ankle dorsiflexion than the
// ankle has (flat sole): the target stops q_target_margin inside the range, with zero rate.
TEST(LegTargetsTest, KeepsJointTargetsInsideTheRangeByTheMargin) {
  rtc_params p;
  rtc_params_default(&p);
  static rtc_controller c;
  static rtc_measurement me;
  ASSERT_EQ(init_upright(&c, p, &me), 0);
  const rtc_robot_params* rp = rtc_robot();
  const double t[3] = {-0.30, c.leg.hip_y[0], -0.32}, v[3] = {0.5, 0, 0.5};
  double q5[5], qd5[5];
  rtc_leg_targets(&c, &me, 0, t, v, q5, qd5);
  for (int k = 0; k < 5; ++k) {
    EXPECT_GE(q5[k], rp->q_min[k] + p.q_target_margin - 1e-12) << k;
    EXPECT_LE(q5[k], rp->q_max[k] - p.q_target_margin + 1e-12) << k;
  }
  EXPECT_DOUBLE_EQ(q5[4], rp->q_min[4] + p.q_target_margin) << "the ankle must be the clamped joint";
  EXPECT_EQ(qd5[4], 0.0);
  p.q_target_margin = -10;  // no clamp: the same target is beyond the ankle's range
  ASSERT_EQ(init_upright(&c, p, &me), 0);
  rtc_leg_targets(&c, &me, 0, t, v, q5, qd5);
  EXPECT_LT(q5[4], rp->q_min[4]);
}

}  // namespace
