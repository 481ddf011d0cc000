// Exact first derivatives of the gait NLP (dual numbers from cosmos_dyn): every
// constraint set's Jacobian against central differences, named per set, and Ipopt's
// own derivative checker, on tiny instances at a perturbed initial guess.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <cosmos/dyn/rbd.hpp>

#include "gait_problem.hpp"
#include "gait_test_util.hpp"
#include "ipopt_adapter.hpp"
#include "solution.hpp"

using namespace cosmos::opt;

namespace {

using testutil::robot;
using testutil::tiny;
using testutil::tiny_hs;
Eigen::VectorXd perturbed_guess(const Problem& p, unsigned seed) {
  return testutil::perturbed_guess(p, seed, 0.02);
}

// Largest |J - J_fd| / (1 + |J|) per set, for entries of the fixed pattern.
void expect_jacobian_matches_fd(const Problem& p, const Eigen::VectorXd& x0) {
  std::vector<int> rows(p.nnz()), cols(p.nnz());
  p.jac_pattern(rows.data(), cols.data());
  std::vector<double> vals(p.nnz());
  p.jac_values(x0.data(), vals.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p.m(), p.n());
  for (int i = 0; i < p.nnz(); ++i) J(rows[i], cols[i]) += vals[i];
  Eigen::MatrixXd Jfd(p.m(), p.n());
  Eigen::VectorXd gp(p.m()), gm(p.m()), x = x0;
  for (int c = 0; c < p.n(); ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0(c)));
    x(c) = x0(c) + h;
    p.constraints(x.data(), gp.data());
    x(c) = x0(c) - h;
    p.constraints(x.data(), gm.data());
    x(c) = x0(c);
    Jfd.col(c) = (gp - gm) / (2 * h);
  }
  for (size_t s = 0; s < p.constraint_sets().size(); ++s) {
    const auto& set = *p.constraint_sets()[s];
    const int r0 = p.row_offset(s);
    const Eigen::MatrixXd a = J.middleRows(r0, set.rows()), b = Jfd.middleRows(r0, set.rows());
    const double err = ((a - b).array().abs() / (1.0 + a.array().abs())).maxCoeff();
    EXPECT_LT(err, 1e-5) << "constraint set " << set.name();
  }
  // Objective gradient.
  Eigen::VectorXd g(p.n());
  p.cost_gradient(x0.data(), g.data());
  for (int c = 0; c < p.n(); ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0(c)));
    x(c) = x0(c) + h;
    const double fp = p.cost(x.data());
    x(c) = x0(c) - h;
    const double fm = p.cost(x.data());
    x(c) = x0(c);
    EXPECT_NEAR(g(c), (fp - fm) / (2 * h), 1e-5 * (1 + std::abs(g(c)))) << "gradient column " << c;
  }
}

}  // namespace

TEST(GaitDerivativesTest, JacobianOfEverySetMatchesCentralDifferencesEnergyObjective) {
  GaitProblem gp(robot().m, robot().ex, tiny(2, "energy", false, 0.0));
  expect_jacobian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 1));
}

TEST(GaitDerivativesTest, JacobianMatchesOnSlopeWithSpeedObjectiveAndPeriodicity) {
  GaitProblem gp(robot().m, robot().ex, tiny(3, "speed_mse", true, 5.0));
  expect_jacobian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 2));
}

TEST(GaitDerivativesTest, IpoptDerivativeCheckerFindsNoErrors) {
  GaitProblem gp(robot().m, robot().ex, tiny(2, "energy", false, 0.0));
  gp.nlp().set_initial_guess(perturbed_guess(gp.nlp(), 3));
  SolverOptions o;
  o.progress = false;
  o.derivative_test = "first-order";
  o.derivative_test_tol = 1e-4;
  EXPECT_EQ(solve(gp.nlp(), o).derivative_test_errors, 0);
}

// lgl-q: the solver's problem (q̇, q̈ substituted) has every set's Jacobian and the gradient
// exact, with the energy objective and on a slope with the speed objective and the
// periodicity rows (which read q̇ at step starts); lgl-q-qdd keeps q̈ and its defect.
TEST(GaitDerivativesTest, LglQJacobianOfEverySetMatchesCentralDifferences) {
  for (const char* kind : {"lgl-q", "lgl-q-qdd"}) {
    SCOPED_TRACE(kind);
    GaitProblem a(robot().m, robot().ex, testutil::tiny_lglq(kind, 2, 5, "energy", false, 0.0));
    expect_jacobian_matches_fd(a.solver_nlp(), perturbed_guess(a.solver_nlp(), 5));
    GaitProblem b(robot().m, robot().ex, testutil::tiny_lglq(kind, 3, 3, "speed_mse", true, 5.0));
    expect_jacobian_matches_fd(b.solver_nlp(), perturbed_guess(b.solver_nlp(), 6));
  }
}

TEST(GaitDerivativesTest, LglQIpoptDerivativeCheckerFindsNoErrors) {
  GaitProblem gp(robot().m, robot().ex, testutil::tiny_lglq("lgl-q", 2, 3, "energy", false, 0.0));
  Problem& p = gp.solver_nlp();
  p.set_initial_guess(perturbed_guess(p, 7));
  SolverOptions o;
  o.progress = false;
  o.derivative_test = "first-order";
  o.derivative_test_tol = 1e-4;
  EXPECT_EQ(solve(p, o).derivative_test_errors, 0);
}

// The solver's problem is nlp() at the expanded point: the same rows (the dropped defects
// hold there to rounding), the same objective; q̇, q̈ are D q, D^2 q; the bound rows hold
// q̇'s bounds; x and the multipliers survive the round trip through nlp()'s layout.
TEST(GaitDerivativesTest, LglQSolverProblemIsTheFullProblemAtTheExpandedPoint) {
  GaitProblem gp(robot().m, robot().ex, testutil::tiny_lglq("lgl-q", 2, 5, "energy", false, 0.0));
  const Problem& full = gp.nlp();
  const Problem& red = gp.solver_nlp();
  ASSERT_NE(gp.reduction(), nullptr);
  EXPECT_EQ(red.n(), full.n() - 2 * 2 * 5 * 16);  // q̇, q̈ of 2 steps x 5 nodes
  const Eigen::VectorXd x = perturbed_guess(red, 8), z = gp.from_solver(x);
  EXPECT_EQ(gp.to_solver(z), x);
  EXPECT_NEAR(red.cost(x.data()), full.cost(z.data()), 1e-12 * (1 + std::abs(full.cost(z.data()))));
  const StepIndex& s1 = gp.step(1);
  const double ts = z(s1.ts);
  const Eigen::MatrixXd& D = gp.transcription().D;
  for (int k = 0; k < gp.nodes(); ++k)
    for (int j = 0; j < 16; ++j) {
      double dq = 0, ddq = 0;
      for (int i = 0; i < gp.nodes(); ++i) dq += D(k, i) * z(s1.q + 16 * i + j);
      for (int i = 0; i < gp.nodes(); ++i) ddq += (D * D)(k, i) * z(s1.q + 16 * i + j);
      EXPECT_NEAR(z(s1.qd + 16 * k + j), 2 / ts * dq, 1e-12);
      EXPECT_NEAR(z(s1.qdd + 16 * k + j), 4 / (ts * ts) * ddq, 1e-9);
    }
  Eigen::VectorXd gf(full.m()), gr(red.m());
  full.constraints(z.data(), gf.data());
  red.constraints(x.data(), gr.data());
  const auto& rsets = red.constraint_sets();
  for (size_t i = 0; i < full.constraint_sets().size(); ++i) {
    const auto& set = *full.constraint_sets()[i];
    const auto it = std::find_if(rsets.begin(), rsets.end(), [&](const auto& r) { return r->name() == set.name(); });
    const Eigen::VectorXd a = gf.segment(full.row_offset(i), set.rows());
    if (it == rsets.end()) {  // dropped: a defect the substitution solves
      EXPECT_TRUE(set.name().rfind("defect_", 0) == 0) << set.name();
      EXPECT_LT(a.cwiseAbs().maxCoeff(), 1e-12) << set.name();
      continue;
    }
    const Eigen::VectorXd b = gr.segment(red.row_offset(it - rsets.begin()), set.rows());
    EXPECT_EQ(a, b) << set.name();
  }
  std::string worst;
  const double vf = full.max_violation(z.data(), &worst);
  EXPECT_NEAR(red.max_violation(x.data(), &worst), vf, 1e-12);
  // Multipliers: reduced -> full -> reduced.
  Eigen::VectorXd lam = Eigen::VectorXd::LinSpaced(red.m(), -1.0, 1.0);
  Eigen::VectorXd zl = Eigen::VectorXd::LinSpaced(red.n(), 0.0, 1.0), zu = zl.reverse();
  Eigen::VectorXd fzl, fzu, flam, rzl, rzu, rlam;
  gp.reduction()->expand_duals(zl, zu, lam, &fzl, &fzu, &flam);
  gp.reduction()->reduce_duals(fzl, fzu, flam, &rzl, &rzu, &rlam);
  EXPECT_EQ(rzl, zl);
  EXPECT_EQ(rzu, zu);
  EXPECT_EQ(rlam, lam);
}

TEST(GaitDerivativesTest, HermiteSimpsonJacobianMatchesCentralDifferences) {
  GaitProblem gp(robot().m, robot().ex, tiny_hs(2, 5, "energy", false, 0.0));
  expect_jacobian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 4));
}

TEST(GaitDerivativesTest, StanceAccelerationRowsAreTheSoleAccelerationAlongTheMotion) {
  // Rows J q̈ + J̇ q̇ at each node = d/dt of the sole's (linear; angular) velocity along
  // q(t) = q + t q̇, q̇(t) = q̇ + t q̈ (central differences), at a perturbed guess.
  GaitProblem gp(robot().m, robot().ex, tiny_hs(1, 5, "energy", false, 0.0));
  ASSERT_TRUE(stance_at_acceleration_level(gp.spec().f));
  const Problem& p = gp.nlp();
  const Eigen::VectorXd x = perturbed_guess(p, 5);
  Eigen::VectorXd g(p.m());
  p.constraints(x.data(), g.data());
  size_t set = 0;
  while (set < p.constraint_sets().size() && p.constraint_sets()[set]->name() != "stance_acceleration/step0") ++set;
  ASSERT_LT(set, p.constraint_sets().size());
  const StepIndex& si = gp.step(0);
  using V16 = Eigen::Matrix<double, 16, 1>;
  for (int k = 0; k < gp.nodes(); ++k) {
    const V16 q = x.segment(si.q + 16 * k, 16), qd = x.segment(si.qd + 16 * k, 16),
              qdd = x.segment(si.qdd + 16 * k, 16);
    const double h = 1e-6;
    Eigen::Vector3d lp, ap, lm, am;
    cosmos::dyn::site_velocity(robot().m, V16(q + h * qd), V16(qd + h * qdd), cosmos::dyn::kLSole, lp, ap);
    cosmos::dyn::site_velocity(robot().m, V16(q - h * qd), V16(qd - h * qdd), cosmos::dyn::kLSole, lm, am);
    Eigen::Matrix<double, 6, 1> fd;
    fd << (lp - lm) / (2 * h), (ap - am) / (2 * h);
    const Eigen::Matrix<double, 6, 1> row = g.segment(p.row_offset(set) + 6 * k, 6);
    EXPECT_LT((row - fd).cwiseAbs().maxCoeff(), 1e-5 * (1 + fd.cwiseAbs().maxCoeff())) << "node " << k;
  }
}

TEST(GaitDerivativesTest, AnalyseReportsTheStanceSoleAccelerationTheRowsSee) {
  // analyse()'s per-step max |J q̈ + J̇ q̇| equals the largest stance_acceleration row.
  GaitProblem gp(robot().m, robot().ex, tiny_hs(2, 5, "energy", false, 0.0));
  const Problem& p = gp.nlp();
  const Eigen::VectorXd x = perturbed_guess(p, 6);
  Eigen::VectorXd g(p.m());
  p.constraints(x.data(), g.data());
  const GaitSolution sol = analyse(gp, x);
  for (int s = 0; s < gp.steps(); ++s) {
    const std::string name = "stance_acceleration/step" + std::to_string(s);
    for (size_t i = 0; i < p.constraint_sets().size(); ++i)
      if (p.constraint_sets()[i]->name() == name) {
        const double rows = g.segment(p.row_offset(i), p.constraint_sets()[i]->rows()).cwiseAbs().maxCoeff();
        EXPECT_GT(rows, 1e-3);  // the perturbed guess is not pinned at acceleration level
        EXPECT_NEAR(sol.steps[s].stance_acc_max, rows, 1e-9 * (1 + rows)) << name;
      }
  }
}

namespace {
void expect_guess_satisfies_defects_and_dynamics(const GaitProblem& gp) {
  const Problem& p = gp.nlp();
  Eigen::VectorXd x(p.n()), g(p.m());
  p.initial_guess(x.data());
  p.constraints(x.data(), g.data());
  for (size_t s = 0; s < p.constraint_sets().size(); ++s) {
    const auto& set = *p.constraint_sets()[s];
    if (set.name().rfind("defect_", 0) == 0 || set.name().rfind("dynamics", 0) == 0 ||
        set.name().rfind("stance_pinned", 0) == 0)
      EXPECT_LT(g.segment(p.row_offset(s), set.rows()).cwiseAbs().maxCoeff(), 1e-8) << set.name();
  }
}
}  // namespace

TEST(GaitDerivativesTest, InitialGuessSatisfiesDefectsAndDynamicsExactly) {
  expect_guess_satisfies_defects_and_dynamics(
      GaitProblem(robot().m, robot().ex, tiny(2, "energy", false, 0.0)));
}

TEST(GaitDerivativesTest, HermiteSimpsonInitialGuessSatisfiesDefectsAndDynamicsExactly) {
  expect_guess_satisfies_defects_and_dynamics(
      GaitProblem(robot().m, robot().ex, tiny_hs(2, 9, "energy", false, 0.0)));
}

// The regularisers (formulation key `regularizer`, costs/regularizer.cpp): gradient against
// central differences with a weight that makes them the larger part of the objective.
TEST(GaitDerivativesTest, EveryRegularizerGradientMatchesCentralDifferences) {
  for (const char* kind : {"torque", "torque_rate", "joint_acceleration"}) {
    GaitProblem gp(robot().m, robot().ex, testutil::tiny_regularized(kind));
    SCOPED_TRACE(kind);
    expect_jacobian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 21));
  }
}

// Closed forms: "torque_rate" is the exact integral of (du/dtau)^2 over each step (LGL, the
// polynomial interpolant), so u = a + b tau on every joint gives 2 b^2 per joint and step,
// and a constant costs nothing; "torque" with u = c gives 2 c^2 (the weights sum to 2).
TEST(GaitDerivativesTest, RegularizerValuesHaveTheirClosedForms) {
  auto value = [](const char* kind, double a, double b) {
    GaitSpec g = tiny(2, "energy", false, 0.0);
    g.f.nodes_per_step = 7;
    g.f.regularizer = kind;
    g.f.regularizer_weight = 1.0;
    GaitProblem gp(robot().m, robot().ex, g);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(gp.nlp().n());
    for (int s = 0; s < gp.steps(); ++s)
      for (int k = 0; k < gp.nodes(); ++k)
        for (int j = 0; j < 10; ++j) x(gp.step(s).u + 10 * k + j) = a + b * gp.transcription().tau(k);
    for (const auto& c : gp.nlp().cost_terms())
      if (c->name() == "regularizer") return c->value(x.data());
    ADD_FAILURE() << "no regularizer cost term";
    return 0.0;
  };
  EXPECT_NEAR(value("torque_rate", 3.0, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(value("torque_rate", 3.0, 2.0), 2 * 10 * 2 * 4.0, 1e-9);
  EXPECT_NEAR(value("torque", 3.0, 0.0), 2 * 10 * 2 * 9.0, 1e-9);
  EXPECT_NEAR(value("joint_acceleration", 3.0, 2.0), 0.0, 1e-12);  // reads q̈, not u
}

TEST(GaitDerivativesTest, EnergyPerTimeGradientMatchesCentralDifferences) {
  GaitSpec g = tiny(2, "energy", false, 0.0);
  g.f.energy_per_time = true;
  GaitProblem gp(robot().m, robot().ex, g);
  expect_jacobian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 43));
}

// energy_form "rate" (costs/energy_objective_eq27.cpp) on level ground and on a slope (with
// the CoG-velocity term) and "joint_power": gradients against central differences.
TEST(GaitDerivativesTest, EnergyFormGradientsMatchCentralDifferences) {
  for (const GaitSpec& g : testutil::tiny_energy_forms()) {
    GaitProblem gp(robot().m, robot().ex, g);
    SCOPED_TRACE(g.name);
    expect_jacobian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 51));
  }
}
