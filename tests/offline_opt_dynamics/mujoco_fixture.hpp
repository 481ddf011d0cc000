// Shared by the dynamics tests: the optimiser's MuJoCo model, our RobotModel of it, and
// random states (q within the joint ranges, base anywhere nearby, any orientation).
#pragma once

#include "cosmos/dyn/rbd.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <random>
#include <string>

namespace cosmos {
namespace dyn {
namespace test {

constexpr int kStates = 25;   // random states per comparison (>= 20)
constexpr double kRelTol = 1e-9;

/// max|a - b| <= tol * max|b| + 1e-12 (relative, with a floor for all-zero references).
template <class A, class B>
::testing::AssertionResult near_rel(const A& a, const B& b, double tol = kRelTol) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  const double ref = b.cwiseAbs().maxCoeff();
  if (err <= tol * ref + 1e-12) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "max error " << err << " vs reference size " << ref;
}

class MujocoFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    char err[1000] = "";
    mm_ = mj_loadXML(COSMOS_DYN_OPT_MODEL, nullptr, err, sizeof err);
    ASSERT_NE(mm_, nullptr) << err;
    md_ = mj_makeData(mm_);
    std::string e;
    ASSERT_TRUE(RobotModel::from_mujoco(mm_, &model_, &e)) << e;
  }
  void TearDown() override {
    if (md_) mj_deleteData(md_);
    if (mm_) mj_deleteModel(mm_);
  }
  /// A random state; seed k gives the same state every run.
  void random_state(int k, VecN<double>& q, VecN<double>& qd) {
    std::mt19937 rng(1234u + static_cast<unsigned>(k));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 3; ++i) q[i] = u(rng);
    for (int i = 3; i < 6; ++i) q[i] = M_PI * u(rng);
    for (int i = 6; i < kNv; ++i) {
      const double lo = model_.q_lower[i], hi = model_.q_upper[i];
      q[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * u(rng);
    }
    for (int i = 0; i < kNv; ++i) qd[i] = 3.0 * u(rng);
  }
  /// Sets qpos/qvel and runs mj_forward (no contacts: the model has no ground).
  void mj_set(const VecN<double>& q, const VecN<double>& qd) {
    for (int i = 0; i < kNv; ++i) {
      md_->qpos[i] = q[i];
      md_->qvel[i] = qd[i];
    }
    mj_forward(mm_, md_);
  }
  /// Calls f(state index, site, MuJoCo site id) for every random state (MuJoCo already
  /// forwarded to it) and every named site.
  template <class F>
  void for_each_state_and_site(F f) {
    for (int s = 0; s < kStates; ++s) {
      VecN<double> q, qd;
      random_state(s, q, qd);
      mj_set(q, qd);
      for (int st = 0; st < kNumSites; ++st)
        f(q, SiteId(st), mj_name2id(mm_, mjOBJ_SITE, kSiteNames[st]));
    }
  }
  mjModel* mm_ = nullptr;
  mjData* md_ = nullptr;
  RobotModel model_;
};

}  // namespace test
}  // namespace dyn
}  // namespace cosmos
