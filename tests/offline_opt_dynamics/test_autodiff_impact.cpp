// Dual-number derivatives against central finite differences, the Jacobian helper, the
// impact map (A1)-(A3), pinned-foot forward dynamics, the Euler convention against the
// free-joint simulator model, and bad input to from_mujoco.
#include "cosmos/dyn/autodiff.hpp"
#include "cosmos/dyn/autodiff_eigen.hpp"
#include "cosmos/dyn/defect.hpp"
#include "cosmos/dyn/impact.hpp"
#include "mujoco_fixture.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace cosmos {
namespace dyn {
namespace test {
namespace {

using Autodiff = MujocoFixture;

// x = [q, q̇, q̈] (48) -> y = [inverse dynamics (16), l_sole position (3), J̇q̇ of r_sole
// (3), ω_c (3), kinetic energy (1)]: the quantities the NLP's node constraints use.
constexpr int kNx = 3 * kNv;
constexpr int kNy = kNv + 3 + 3 + 3 + 1;

struct NodeFunction {
  const RobotModel* m;
  template <class S>
  void operator()(const S* x, S* y) const {
    VecN<S> q, qd, qdd, tau;
    for (int i = 0; i < kNv; ++i) {
      q[i] = x[i];
      qd[i] = x[kNv + i];
      qdd[i] = x[2 * kNv + i];
    }
    Kinematics<S> k;
    forward_kinematics(*m, q, k);
    forward_velocity(*m, qd, k);
    inverse_dynamics_k(*m, k, qd, qdd, tau);
    const Vec3<S> p = site_position_k(*m, k, kLSole);
    Vec3<S> lin, ang;
    site_jdot_qdot_k(*m, k, qd, kRSole, lin, ang);
    Centroidal<S> c;
    centroidal_k(*m, k, c);
    for (int i = 0; i < kNv; ++i) y[i] = tau[i];
    for (int i = 0; i < 3; ++i) {
      y[kNv + i] = p[i];
      y[kNv + 3 + i] = lin[i];
      y[kNv + 6 + i] = c.omega[i];
    }
    y[kNv + 9] = kinetic_energy_k(*m, k, qd);
  }
};


TEST_F(Autodiff, DualJacobianEqualsCentralFiniteDifferences) {
  NodeFunction fn{&model_};
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    std::mt19937 rng(99 + s);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    double x[kNx], y[kNy], y0[kNy], jac[kNy * kNx];
    for (int i = 0; i < kNv; ++i) {
      x[i] = q[i];
      x[kNv + i] = qd[i];
      x[2 * kNv + i] = u(rng);
    }
    value_and_jacobian<kNx, kNy>(fn, x, y, jac);
    fn(static_cast<const double*>(x), y0);
    // The value part is the double result (up to summation order: Eigen vectorises double).
    for (int r = 0; r < kNy; ++r) EXPECT_NEAR(y[r], y0[r], 1e-12 * (1 + std::abs(y0[r])));
    const double h = 1e-6;
    double worst = 0;
    for (int c = 0; c < kNx; ++c) {
      double xp[kNx], xm[kNx], yp[kNy], ym[kNy];
      std::copy(x, x + kNx, xp);
      std::copy(x, x + kNx, xm);
      xp[c] += h;
      xm[c] -= h;
      fn(static_cast<const double*>(xp), yp);
      fn(static_cast<const double*>(xm), ym);
      for (int r = 0; r < kNy; ++r) {
        const double fd = (yp[r] - ym[r]) / (2 * h);
        const double err = std::abs(fd - jac[r * kNx + c]) / (1.0 + std::abs(fd));
        worst = std::max(worst, err);
      }
    }
    EXPECT_LT(worst, 1e-6) << "state " << s;
  }
}

TEST_F(Autodiff, ChunkedJacobianEqualsSinglePass) {
  NodeFunction fn{&model_};
  VecN<double> q, qd;
  random_state(5, q, qd);
  double x[kNx], y1[kNy], y2[kNy], j1[kNy * kNx], j2[kNy * kNx];
  for (int i = 0; i < kNv; ++i) {
    x[i] = q[i];
    x[kNv + i] = qd[i];
    x[2 * kNv + i] = 0.1 * i;
  }
  value_and_jacobian<kNx, kNy>(fn, x, y1, j1);
  value_and_jacobian<kNx, kNy, 20>(fn, x, y2, j2);  // 20 + 20 + 8 columns
  for (int i = 0; i < kNy; ++i) EXPECT_DOUBLE_EQ(y1[i], y2[i]);
  for (int i = 0; i < kNy * kNx; ++i) EXPECT_NEAR(j1[i], j2[i], 1e-12 * (1 + std::abs(j1[i])));
}

TEST_F(Autodiff, EigenAutoDiffJacobianEqualsDualJacobian) {
  NodeFunction fn{&model_};
  for (int s = 0; s < 5; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    double x[kNx], y1[kNy], y2[kNy], j1[kNy * kNx], j2[kNy * kNx];
    for (int i = 0; i < kNv; ++i) {
      x[i] = q[i];
      x[kNv + i] = qd[i];
      x[2 * kNv + i] = -0.2 * i;
    }
    value_and_jacobian<kNx, kNy>(fn, x, y1, j1);
    value_and_jacobian_eigen<kNx, kNy>(fn, x, y2, j2);
    for (int i = 0; i < kNy; ++i) EXPECT_NEAR(y1[i], y2[i], 1e-12 * (1 + std::abs(y1[i])));
    for (int i = 0; i < kNy * kNx; ++i) EXPECT_NEAR(j1[i], j2[i], 1e-11 * (1 + std::abs(j1[i])));
  }
}

// The residual of eqs. (2) + (4) is zero at the pinned forward-dynamics solution, and not
// elsewhere.
TEST_F(Autodiff, PinnedResidualVanishesAtForwardDynamicsSolution) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd, tau, qdd;
    random_state(s, q, qd);
    double motor[kNj];
    tau.setZero();
    for (int j = 0; j < kNj; ++j) {
      motor[j] = u(rng);
      tau[kLegOffset + j] = model_.gear[kLegOffset + j] * motor[j];
    }
    Eigen::Matrix<double, 6, 1> lambda;
    ASSERT_TRUE(forward_dynamics_pinned(model_, q, qd, tau, kRSole, qdd, lambda));
    double r[kPinnedResidualRows];
    pinned_dynamics_residual(model_, q.data(), qd.data(), qdd.data(), motor, lambda.data(), kRSole, r);
    double worst = 0;
    for (double v : r) worst = std::max(worst, std::abs(v));
    EXPECT_LT(worst, 1e-8 * (1 + tau.cwiseAbs().maxCoeff() + qdd.cwiseAbs().maxCoeff())) << "state " << s;
    motor[2] += 1.0;  // one more N m at the left hip pitch: eq. (2) row of that joint moves by -gear
    pinned_dynamics_residual(model_, q.data(), qd.data(), qdd.data(), motor, lambda.data(), kRSole, r);
    EXPECT_NEAR(r[kLHipPitch], -model_.gear[kLHipPitch], 1e-8);
  }
}

TEST(DualTest, ElementaryFunctionsHaveExactDerivatives) {
  using D = Dual<2>;
  const D x = D::variable(0.7, 0), y = D::variable(-1.3, 1);
  const D f = sin(x) * cos(y) + exp(x) / (2.0 + y * y) - sqrt(x) + atan2(y, x) + pow(x, 3.0);
  const double fx = std::cos(0.7) * std::cos(-1.3) + std::exp(0.7) / (2 + 1.69) -
                    0.5 / std::sqrt(0.7) + (-(-1.3)) / (0.49 + 1.69) + 3 * 0.49;
  const double fy = -std::sin(0.7) * std::sin(-1.3) - std::exp(0.7) * 2 * (-1.3) / std::pow(3.69, 2) +
                    0.7 / (0.49 + 1.69);
  EXPECT_NEAR(f.d[0], fx, 1e-14);
  EXPECT_NEAR(f.d[1], fy, 1e-14);
  EXPECT_TRUE(x < y + 3.0);
  EXPECT_DOUBLE_EQ(value(abs(y)), 1.3);
  EXPECT_DOUBLE_EQ(abs(y).d[1], -1.0);
}

// --- impact map ---------------------------------------------------------------------------
template <int K>
void check_impact(const RobotModel& m, const VecN<double>& q, const VecN<double>& qdm) {
  Mat6N<double> J6;
  site_jacobian6(m, q, kRSole, J6);
  const Eigen::Matrix<double, K, kNv> J = J6.topRows<K>();
  VecN<double> qdp;
  Eigen::Matrix<double, K, 1> dF;
  ASSERT_TRUE(impact_map<K>(m, q, qdm, J, qdp, dF));
  MatN<double> D;
  mass_matrix(m, q, D);
  // (A2): the landing foot stops.
  EXPECT_LT((J * qdp).cwiseAbs().maxCoeff(), 1e-10 * (1 + qdm.cwiseAbs().maxCoeff()));
  // (A1): momentum jump = J^T impulse.
  EXPECT_TRUE(near_rel(VecN<double>(D * (qdp - qdm)), VecN<double>(J.transpose() * dF)));
  // A plastic impact never adds kinetic energy.
  EXPECT_LE(kinetic_energy(m, q, qdp), kinetic_energy(m, q, qdm) + 1e-12);
  // Position is continuous: only velocities change, so the other foot's velocity jump is
  // the one the impulse explains. (The map is a projection: applying it twice is a no-op.)
  VecN<double> qdpp;
  Eigen::Matrix<double, K, 1> dF2;
  ASSERT_TRUE(impact_map<K>(m, q, qdp, J, qdpp, dF2));
  EXPECT_TRUE(near_rel(qdpp, qdp, 1e-9));
}

TEST_F(Autodiff, ImpactMapStopsFlatFootAndBalancesMomentum) {
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    check_impact<6>(model_, q, qd);
    check_impact<3>(model_, q, qd);
  }
}

TEST_F(Autodiff, ImpactMapRejectsRankDeficientContactJacobian) {
  VecN<double> q, qd, qdp;
  random_state(1, q, qd);
  Eigen::Matrix<double, 3, kNv> J = Eigen::Matrix<double, 3, kNv>::Zero();
  Eigen::Matrix<double, 3, 1> dF;
  qdp.setConstant(42.0);
  EXPECT_FALSE(impact_map<3>(model_, q, qd, J, qdp, dF));
  EXPECT_EQ(qdp[0], 42.0);  // outputs untouched
}

TEST_F(Autodiff, PinnedForwardDynamicsKeepsFootStillAndSatisfiesEquationTwo) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd, tau, qdd, id;
    random_state(s, q, qd);
    tau.setZero();
    for (int i = kLegOffset; i < kNv; ++i) tau[i] = u(rng);
    Eigen::Matrix<double, 6, 1> lambda;
    ASSERT_TRUE(forward_dynamics_pinned(model_, q, qd, tau, kLSole, qdd, lambda));
    Mat6N<double> J;
    site_jacobian6(model_, q, kLSole, J);
    Vec3<double> al, aa;
    site_jdot_qdot(model_, q, qd, kLSole, al, aa);
    Eigen::Matrix<double, 6, 1> foot_acc;
    foot_acc << al, aa;
    foot_acc += J * qdd;
    EXPECT_LT(foot_acc.cwiseAbs().maxCoeff(), 1e-8 * (1 + qdd.cwiseAbs().maxCoeff()));  // eq. (4)
    inverse_dynamics(model_, q, qd, qdd, id);
    EXPECT_TRUE(near_rel(id, VecN<double>(tau + J.transpose() * lambda)));  // eq. (2)
  }
}

TEST_F(Autodiff, FreeForwardDynamicsInvertsInverseDynamics) {
  VecN<double> q, qd, tau, qdd, back;
  random_state(2, q, qd);
  tau.setLinSpaced(-5, 5);
  forward_dynamics(model_, q, qd, tau, qdd);
  inverse_dynamics(model_, q, qd, qdd, back);
  EXPECT_TRUE(near_rel(back, tau));
}

// --- Euler convention and bad input ---------------------------------------------------------
TEST_F(Autodiff, OptimiserPoseEqualsFreeJointPoseWithZYXQuaternion) {
  char err[1000] = "";
  const std::string sim_path = std::string(COSMOS_DYN_OPT_MODEL).replace(
      std::string(COSMOS_DYN_OPT_MODEL).rfind("cosmos_opt.xml"), 14, "cosmos.xml");
  mjModel* ms = mj_loadXML(sim_path.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(ms, nullptr) << err;
  mjData* ds = mj_makeData(ms);
  ASSERT_EQ(ms->nq, 17);
  for (int s = 0; s < kStates; ++s) {
    VecN<double> q, qd;
    random_state(s, q, qd);
    mj_set(q, qd);
    const Eigen::Quaterniond qt = Eigen::AngleAxisd(q[kBaseYaw], Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(q[kBasePitch], Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(q[kBaseRoll], Eigen::Vector3d::UnitX());
    const double qpos[7] = {q[0], q[1], q[2], qt.w(), qt.x(), qt.y(), qt.z()};
    std::copy(qpos, qpos + 7, ds->qpos);
    for (int i = 0; i < kNj; ++i) ds->qpos[7 + i] = q[kLegOffset + i];
    mj_kinematics(ms, ds);
    for (int st = 0; st < kNumSites; ++st) {
      const int is = mj_name2id(ms, mjOBJ_SITE, kSiteNames[st]);
      const Eigen::Map<const Vec3<double>> p_sim(ds->site_xpos + 3 * is);
      EXPECT_TRUE(near_rel(site_position(model_, q, SiteId(st)), p_sim)) << kSiteNames[st];
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_sim(ds->site_xmat + 9 * is);
      EXPECT_TRUE(near_rel(site_rotation(model_, q, SiteId(st)), Mat3<double>(R_sim)));
    }
    const int torso = mj_name2id(ms, mjOBJ_BODY, "torso");
    const Mat3<double> R = qt.toRotationMatrix();
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Rt(ds->xmat + 9 * torso);
    EXPECT_TRUE(near_rel(Mat3<double>(Rt), R));
  }
  mj_deleteData(ds);
  mj_deleteModel(ms);
}

TEST(RobotModelTest, RejectsFreeJointModelWithOneLine) {
  char err[1000] = "";
  std::string path = COSMOS_DYN_OPT_MODEL;
  path.replace(path.rfind("cosmos_opt.xml"), 14, "cosmos.xml");
  mjModel* ms = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  ASSERT_NE(ms, nullptr) << err;
  RobotModel r;
  std::string e;
  EXPECT_FALSE(RobotModel::from_mujoco(ms, &r, &e));
  EXPECT_NE(e.find("nq=17"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_THROW(RobotModel::from_mujoco(ms), std::invalid_argument);
  mj_deleteModel(ms);
}

TEST(RobotModelTest, LoadReportsMissingFile) {
  RobotModel r;
  std::string e;
  EXPECT_FALSE(RobotModel::load("/nonexistent/cosmos_opt.xml", &r, &e));
  EXPECT_NE(e.find("/nonexistent/cosmos_opt.xml"), std::string::npos) << e;
}

TEST(RobotModelTest, ReadsMassesLimitsAndActuatorsFromTheModel) {
  char err[1000] = "";
  mjModel* mm = mj_loadXML(COSMOS_DYN_OPT_MODEL, nullptr, err, sizeof err);
  ASSERT_NE(mm, nullptr) << err;
  RobotModel r = RobotModel::from_mujoco(mm);
  for (int i = 0; i < kNv; ++i) {
    const int j = mj_name2id(mm, mjOBJ_JOINT, kCoordNames[i]);
    EXPECT_EQ(r.links[i].armature, mm->dof_armature[i]);
    if (mm->jnt_limited[j]) EXPECT_EQ(r.q_upper[i], mm->jnt_range[2 * j + 1]);
    else EXPECT_TRUE(std::isinf(r.q_upper[i]));
    EXPECT_EQ(r.gear[i] != 0, i >= kLegOffset);  // base coordinates are unactuated (B = [0; R])
  }
  EXPECT_EQ(r.tau_upper[kLKnee], mm->actuator_ctrlrange[2 * 3 + 1]);
  mj_deleteModel(mm);
}

}  // namespace
}  // namespace test
}  // namespace dyn
}  // namespace cosmos
