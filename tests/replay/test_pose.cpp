// The replay tools' poses: the paper's 16 coordinates put on models/cosmos.xml's free joint
// (set_pose_paper) give the same body as qpos = q on models/cosmos_opt.xml, and the
// interface joints sit at qpos[6..15] there (so a solution's q is cosmos_opt's qpos).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "cosmos_joints.hpp"
#include "pose.hpp"

namespace {

struct Model {
  explicit Model(const char* f) {
    char err[1000] = "";
    m = mj_loadXML(f, nullptr, err, sizeof err);
    EXPECT_NE(m, nullptr) << err;
    if (m) d = mj_makeData(m);
  }
  ~Model() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

TEST(ReplayPose, PaperCoordinatesMatchTheOptimiserModel) {
  Model sim(COSMOS_MODEL_DIR "/cosmos.xml"), opt(COSMOS_MODEL_DIR "/cosmos_opt.xml");
  ASSERT_TRUE(sim.m && opt.m);
  ASSERT_EQ(opt.m->nq, 16);
  for (int i = 0; i < simb::kNJ; ++i) {
    const int j = mj_name2id(opt.m, mjOBJ_JOINT, simb::kJointNames[i]);
    ASSERT_GE(j, 0);
    EXPECT_EQ(opt.m->jnt_qposadr[j], 6 + i) << simb::kJointNames[i];
  }
  simb::PoseMap pm;
  ASSERT_EQ(simb::pose_map(sim.m, &pm), "");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    double q[16];
    for (double& x : q) x = u(rng);
    q[2] += 0.6;
    for (int k = 0; k < 16; ++k) opt.d->qpos[k] = q[k];
    mj_kinematics(opt.m, opt.d);
    simb::set_pose_paper(sim.m, sim.d, pm, q);
    for (int b = 1; b < opt.m->nbody; ++b) {
      const char* name = mj_id2name(opt.m, mjOBJ_BODY, b);
      const int sb = mj_name2id(sim.m, mjOBJ_BODY, name);
      ASSERT_GE(sb, 0) << name;
      for (int k = 0; k < 3; ++k) {
        const double e = std::fabs(sim.d->xpos[3 * sb + k] - opt.d->xpos[3 * b + k]);
        worst = std::max(worst, e);
        EXPECT_LT(e, 1e-9) << name << " axis " << k << " trial " << trial;
      }
      for (int k = 0; k < 9; ++k)
        EXPECT_NEAR(sim.d->xmat[9 * sb + k], opt.d->xmat[9 * b + k], 1e-9) << name;
    }
  }
  std::printf("worst body position difference %.3g m\n", worst);
}

TEST(ReplayPose, FloorTiltsLikeSimBridge) {
  Model sim(COSMOS_MODEL_DIR "/cosmos.xml");
  ASSERT_TRUE(sim.m);
  simb::PoseMap pm;
  ASSERT_EQ(simb::pose_map(sim.m, &pm), "");
  const double s = 5 * M_PI / 180;
  simb::set_floor_slope(sim.m, &pm, s);
  const double q[16] = {0, 0, 0.6, 0, 0, 0, 0, 0, -0.35, 0.7, -0.35, 0, 0, -0.35, 0.7, -0.35};
  simb::set_pose_paper(sim.m, sim.d, pm, q);
  const double* R = sim.d->geom_xmat + 9 * pm.floor;  // the plane's normal is its z column
  EXPECT_NEAR(R[2], -std::sin(s), 1e-12);               // uphill along +x
  EXPECT_NEAR(R[8], std::cos(s), 1e-12);
}

}  // namespace
