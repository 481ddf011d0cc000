// The templated dynamics (double) against MuJoCo 2.2.2 on models/cosmos_opt.xml, at
// kStates random states each, to 1e-9 relative.
#include "mujoco_fixture.hpp"

#include <Eigen/Dense>

namespace cosmos {
namespace dyn {
namespace test {
namespace {

using RowMat3N = Eigen::Matrix<double, 3, kNv, Eigen::RowMajor>;
using RowMatN = Eigen::Matrix<double, kNv, kNv, Eigen::RowMajor>;
class RbdVsMujoco : public MujocoFixture {
 protected:
  void expect_bias_forces_match_mujoco() {
    for (int s = 0; s < kStates; ++s) {
      VecN<double> q, qd, h;
      random_state(s, q, qd);
      mj_set(q, qd);
      bias_forces(model_, q, qd, h);
      EXPECT_TRUE(near_rel(h, Eigen::Map<const VecN<double>>(md_->qfrc_bias))) << "state " << s;
    }
  }
};

TEST_F(RbdVsMujoco, MassMatrixEqualsMjFullMIncludingArmature) {
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    mj_set(q, qd);
    RowMatN Mmj;
    mj_fullM(mm_, Mmj.data(), md_->qM);
    MatN<double> M;
    mass_matrix(model_, q, M);
    EXPECT_TRUE(near_rel(M, MatN<double>(Mmj))) << "state " << s;
  }
  // armature is on the diagonal: a leg coordinate carries 0.02 more than it would without
  EXPECT_GT(model_.links[kLKnee].armature, 0.0);
}

TEST_F(RbdVsMujoco, BiasForcesEqualQfrcBias) {
  expect_bias_forces_match_mujoco();
}

TEST_F(RbdVsMujoco, GravityAloneEqualsQfrcBiasAtRest) {
  VecN<double> q, qd, h;
  random_state(0, q, qd);
  qd.setZero();
  mj_set(q, qd);
  bias_forces(model_, q, qd, h);
  EXPECT_TRUE(near_rel(h, Eigen::Map<const VecN<double>>(md_->qfrc_bias)));
  // The base z coordinate carries the whole weight.
  EXPECT_NEAR(h[kBaseZ], -model_.total_mass * model_.gravity.z(), 1e-9);
}

// Slope walking tilts gravity (a 5 degree slope about y): setting model.gravity is enough.
TEST_F(RbdVsMujoco, BiasForcesFollowTiltedGravity) {
  const double a = 5.0 * M_PI / 180.0, g = model_.gravity.norm();
  model_.gravity = Eigen::Vector3d(-g * std::sin(a), 0, -g * std::cos(a));
  for (int d = 0; d < 3; ++d) mm_->opt.gravity[d] = model_.gravity[d];
  expect_bias_forces_match_mujoco();
  VecN<double> q, qd, h;
  random_state(0, q, qd);
  qd.setZero();
  bias_forces(model_, q, qd, h);
  EXPECT_NEAR(h[kBaseX], model_.total_mass * g * std::sin(a), 1e-9);  // pulled down the slope
}

TEST_F(RbdVsMujoco, InverseDynamicsEqualsMjInverse) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd, qdd, tau;
    random_state(s, q, qd);
    for (int i = 0; i < kNv; ++i) qdd[i] = u(rng);
    mj_set(q, qd);
    for (int i = 0; i < kNv; ++i) md_->qacc[i] = qdd[i];
    mj_inverse(mm_, md_);
    inverse_dynamics(model_, q, qd, qdd, tau);
    EXPECT_TRUE(near_rel(tau, Eigen::Map<const VecN<double>>(md_->qfrc_inverse))) << "state " << s;
  }
}

// inverse_dynamics_power: over all links lam^T tau of mj_inverse; the torso's and the two
// legs' parts (disjoint link sets) add up to it, and a leg's part does not move with the
// other leg's coordinates (what the per-leg Hessian passes of eq. 2 rely on).
TEST_F(RbdVsMujoco, InverseDynamicsPowerIsLamTransposeMjInverseAndSplitsByLeg) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  const unsigned left = 0x1Fu << kLHipRoll, right = 0x1Fu << kRHipRoll;
  const unsigned torso = kAllLinks & ~(left | right);
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd, qdd, lam;
    random_state(s, q, qd);
    for (int i = 0; i < kNv; ++i) qdd[i] = u(rng), lam[i] = u(rng);
    mj_set(q, qd);
    for (int i = 0; i < kNv; ++i) md_->qacc[i] = qdd[i];
    mj_inverse(mm_, md_);
    const double ref = lam.dot(Eigen::Map<const VecN<double>>(md_->qfrc_inverse));
    const double all = inverse_dynamics_power(model_, q, qd, qdd, lam, kAllLinks);
    const double parts = inverse_dynamics_power(model_, q, qd, qdd, lam, torso) +
                         inverse_dynamics_power(model_, q, qd, qdd, lam, left) +
                         inverse_dynamics_power(model_, q, qd, qdd, lam, right);
    const double scale = 1.0 + std::abs(ref);
    EXPECT_NEAR(all, ref, 1e-9 * scale) << "state " << s;
    EXPECT_NEAR(parts, ref, 1e-9 * scale) << "state " << s;
    VecN<double> q2 = q, qd2 = qd, qdd2 = qdd;
    for (int j = kRHipRoll; j < kRHipRoll + 5; ++j) q2[j] += 0.3, qd2[j] -= 1.0, qdd2[j] += 2.0;
    EXPECT_EQ(inverse_dynamics_power(model_, q2, qd2, qdd2, lam, torso | left),
              inverse_dynamics_power(model_, q, qd, qdd, lam, torso | left)) << "state " << s;
  }
}

TEST_F(RbdVsMujoco, SitePositionsAndRotationsEqualSiteXposXmat) {
  for_each_state_and_site([&](const VecN<double>& q, SiteId st, int id) {
    const Vec3<double> p = site_position(model_, q, st);
    const Mat3<double> R = site_rotation(model_, q, st);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rmj(md_->site_xmat + 9 * id);
    EXPECT_TRUE(near_rel(p, Eigen::Map<const Vec3<double>>(md_->site_xpos + 3 * id))) << kSiteNames[st];
    EXPECT_TRUE(near_rel(R, Mat3<double>(Rmj))) << kSiteNames[st];
  });
}

TEST_F(RbdVsMujoco, SiteJacobiansEqualMjJacSite) {
  for_each_state_and_site([&](const VecN<double>& q, SiteId st, int id) {
    RowMat3N jp, jr;
    mj_jacSite(mm_, md_, jp.data(), jr.data(), id);
    Mat3N<double> Jp, Jr;
    site_jacobian(model_, q, st, Jp, Jr);
    EXPECT_TRUE(near_rel(Jp, Mat3N<double>(jp))) << kSiteNames[st];
    EXPECT_TRUE(near_rel(Jr, Mat3N<double>(jr))) << kSiteNames[st];
    Mat6N<double> J6;
    site_jacobian6(model_, q, st, J6);
    EXPECT_TRUE(near_rel(Mat3N<double>(J6.topRows<3>()), Mat3N<double>(jp)));
    EXPECT_TRUE(near_rel(Mat3N<double>(J6.bottomRows<3>()), Mat3N<double>(jr)));
  });
}

TEST_F(RbdVsMujoco, SiteVelocityEqualsJacobianTimesQdot) {
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    mj_set(q, qd);
    const int id = mj_name2id(mm_, mjOBJ_SITE, "r_sole");
    RowMat3N jp, jr;
    mj_jacSite(mm_, md_, jp.data(), jr.data(), id);
    Vec3<double> lin, ang;
    site_velocity(model_, q, qd, kRSole, lin, ang);
    EXPECT_TRUE(near_rel(lin, Vec3<double>(jp * qd)));
    EXPECT_TRUE(near_rel(ang, Vec3<double>(jr * qd)));
  }
}

// MuJoCo's site acceleration at q̈ = 0 (mj_rnePostConstraint + mj_objectAcceleration) is
// J̇q̇ plus the world's fictitious acceleration -g on the linear part.
TEST_F(RbdVsMujoco, JdotQdotEqualsMujocoSiteAccelerationAtZeroQacc) {
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    mj_set(q, qd);
    for (int i = 0; i < kNv; ++i) md_->qacc[i] = 0;
    mj_rnePostConstraint(mm_, md_);
    for (SiteId st : {kLSole, kRAnkleFt}) {
      const int id = mj_name2id(mm_, mjOBJ_SITE, kSiteNames[st]);
      mjtNum acc[6];
      mj_objectAcceleration(mm_, md_, mjOBJ_SITE, id, acc, 0);
      Vec3<double> lin, ang;
      site_jdot_qdot(model_, q, qd, st, lin, ang);
      EXPECT_TRUE(near_rel(ang, Vec3<double>(acc[0], acc[1], acc[2]))) << "state " << s;
      EXPECT_TRUE(near_rel(Vec3<double>(lin - model_.gravity),
                           Vec3<double>(acc[3], acc[4], acc[5]))) << "state " << s;
    }
  }
}

TEST_F(RbdVsMujoco, JdotQdotEqualsFiniteDifferenceOfJacobianAlongQdot) {
  const double eps = 1e-6;
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    Mat3N<double> Jp1, Jr1, Jp0, Jr0;
    site_jacobian(model_, VecN<double>(q + eps * qd), kLSole, Jp1, Jr1);
    site_jacobian(model_, VecN<double>(q - eps * qd), kLSole, Jp0, Jr0);
    const Vec3<double> lin_fd = (Jp1 - Jp0) * qd / (2 * eps);
    const Vec3<double> ang_fd = (Jr1 - Jr0) * qd / (2 * eps);
    Vec3<double> lin, ang;
    site_jdot_qdot(model_, q, qd, kLSole, lin, ang);
    EXPECT_TRUE(near_rel(lin, lin_fd, 1e-6)) << "state " << s;
    EXPECT_TRUE(near_rel(ang, ang_fd, 1e-6)) << "state " << s;
  }
}

TEST_F(RbdVsMujoco, CentreOfMassPositionVelocityAndMomentumEqualSubtreeQuantities) {
  const int torso = mj_name2id(mm_, mjOBJ_BODY, "torso");
  double mass = 0;
  for (int b = 1; b < mm_->nbody; ++b) mass += mm_->body_mass[b];
  EXPECT_NEAR(model_.total_mass, mass, 1e-12);
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    mj_set(q, qd);
    mj_subtreeVel(mm_, md_);
    Centroidal<double> c;
    centroidal(model_, q, qd, c);
    const Eigen::Map<const Vec3<double>> com_mj(md_->subtree_com + 3 * torso);
    EXPECT_TRUE(near_rel(com_position(model_, q), com_mj));
    EXPECT_TRUE(near_rel(c.com, com_mj));
    EXPECT_TRUE(near_rel(c.vcom, Eigen::Map<const Vec3<double>>(md_->subtree_linvel + 3 * torso)));
    EXPECT_TRUE(near_rel(com_velocity(model_, q, qd), c.vcom));
    EXPECT_TRUE(near_rel(c.L, Eigen::Map<const Vec3<double>>(md_->subtree_angmom + 3 * torso)))
        << "state " << s;
    EXPECT_TRUE(near_rel(Vec3<double>(c.I * c.omega), c.L));
  }
}

TEST_F(RbdVsMujoco, KineticAndPotentialEnergyEqualMujoco) {
  mm_->opt.enableflags |= mjENBL_ENERGY;
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    mj_set(q, qd);
    RowMatN Mmj;
    mj_fullM(mm_, Mmj.data(), md_->qM);
    const double T_ref = 0.5 * qd.dot(Mmj * qd);
    EXPECT_NEAR(kinetic_energy(model_, q, qd), T_ref, kRelTol * T_ref);
    EXPECT_NEAR(md_->energy[1], T_ref, kRelTol * T_ref);  // MuJoCo agrees with itself
    EXPECT_NEAR(potential_energy(model_, q), md_->energy[0],
                kRelTol * std::abs(md_->energy[0]) + 1e-12);
  }
}

// With the legs frozen relative to the torso, the robot is one rigid body: ω_c is the
// torso's angular velocity and the lumped kinetic energy of eq. (18) is the whole of it.
TEST_F(RbdVsMujoco, CentroidalAngularVelocityIsTorsoRateWhenLegsAreFrozen) {
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    qd.tail<kNj>().setZero();
    Centroidal<double> c;
    centroidal(model_, q, qd, c);
    Mat3N<double> Jp, Jr;
    site_jacobian(model_, q, kImu, Jp, Jr);
    EXPECT_TRUE(near_rel(c.omega, Vec3<double>(Jr * qd)));
    const double T = kinetic_energy(model_, q, qd);
    EXPECT_NEAR(centroidal_kinetic_energy(c), T, kRelTol * T);
  }
  // ...and with the legs moving it is strictly less (internal motion is not lumped).
  VecN<double> q, qd;
  random_state(3, q, qd);
  Centroidal<double> c;
  centroidal(model_, q, qd, c);
  EXPECT_LT(centroidal_kinetic_energy(c), kinetic_energy(model_, q, qd));
}

}  // namespace
}  // namespace test
}  // namespace dyn
}  // namespace cosmos
