// Exact second derivatives of the gait NLP (Ipopt's eval_h): the second-order duals
// against closed forms, every constraint set's and the objective's Hessian against
// central differences of the exact Jacobian / gradient, and Ipopt's own second-order
// derivative checker, on tiny instances at a perturbed initial guess.
#include <gtest/gtest.h>

#include <cosmos/dyn/hessian.hpp>
#include <cosmos/dyn/rbd.hpp>

#include <random>

#include "gait_problem.hpp"
#include "gait_test_util.hpp"
#include "ipopt_adapter.hpp"

using namespace cosmos::opt;
using cosmos::dyn::Dual2;

namespace {

using testutil::robot;
using testutil::tiny;
using testutil::tiny_hs;
Eigen::VectorXd perturbed_guess(const Problem& p, unsigned seed) {
  return testutil::perturbed_guess(p, seed, 0.05);
}

// The exact Hessian as a dense symmetric matrix.
Eigen::MatrixXd dense_hessian(const Problem& p, const Eigen::VectorXd& x, double sigma,
                              const Eigen::VectorXd& lambda) {
  std::vector<int> r(p.hess_nnz()), c(p.hess_nnz());
  std::vector<double> v(p.hess_nnz());
  p.hess_pattern(r.data(), c.data());
  p.hess_values(x.data(), sigma, lambda.data(), v.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p.n(), p.n());
  for (int i = 0; i < p.hess_nnz(); ++i) {
    EXPECT_GE(r[i], c[i]) << "pattern must be the lower triangle";
    H(r[i], c[i]) += v[i];
    if (r[i] != c[i]) H(c[i], r[i]) += v[i];
  }
  return H;
}

// Per constraint set (its rows' multipliers random, all others 0) and for the objective:
// the exact Hessian against central differences of lambda . J(x) (resp. grad f) column by
// column. Everything outside the pattern must come out 0 too.
void expect_hessian_matches_fd(const Problem& p, const Eigen::VectorXd& x0, unsigned seed) {
  ASSERT_TRUE(p.has_hessian()) << p.hessian_missing();
  const auto& sets = p.constraint_sets();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  Eigen::VectorXd lam(p.m());
  for (int i = 0; i < p.m(); ++i) lam(i) = d(rng);
  std::vector<int> jr(p.nnz()), jc(p.nnz());
  p.jac_pattern(jr.data(), jc.data());
  std::vector<int> set_of_row(p.m());
  for (size_t s = 0; s < sets.size(); ++s)
    for (int r = 0; r < sets[s]->rows(); ++r) set_of_row[p.row_offset(s) + r] = static_cast<int>(s);
  // FD: column c of d/dx (lam_set . J) for every set at once, and of grad f.
  std::vector<Eigen::MatrixXd> Hfd(sets.size() + 1, Eigen::MatrixXd::Zero(p.n(), p.n()));
  std::vector<double> vp(p.nnz()), vm(p.nnz());
  Eigen::VectorXd gp(p.n()), gm(p.n()), x = x0;
  for (int c = 0; c < p.n(); ++c) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0(c)));
    x(c) = x0(c) + h;
    p.jac_values(x.data(), vp.data());
    p.cost_gradient(x.data(), gp.data());
    x(c) = x0(c) - h;
    p.jac_values(x.data(), vm.data());
    p.cost_gradient(x.data(), gm.data());
    x(c) = x0(c);
    for (int e = 0; e < p.nnz(); ++e)
      Hfd[set_of_row[jr[e]]](jc[e], c) += lam(jr[e]) * (vp[e] - vm[e]) / (2 * h);
    Hfd.back().col(c) = (gp - gm) / (2 * h);
  }
  for (size_t s = 0; s <= sets.size(); ++s) {
    Eigen::VectorXd l = Eigen::VectorXd::Zero(p.m());
    if (s < sets.size()) l.segment(p.row_offset(s), sets[s]->rows()) = lam.segment(p.row_offset(s), sets[s]->rows());
    const Eigen::MatrixXd H = dense_hessian(p, x0, s < sets.size() ? 0.0 : 1.0, l);
    const double scale = 1.0 + H.cwiseAbs().maxCoeff();
    const double err = (H - Hfd[s]).cwiseAbs().maxCoeff() / scale;
    EXPECT_LT(err, 1e-6) << (s < sets.size() ? "constraint set " + sets[s]->name() : "objective")
                         << " (max |H| " << scale - 1 << ")";
  }
}

}  // namespace

TEST(Dual2Test, MatchesClosedFormGradientAndHessian) {
  // f = sin(a) b^2 + a / b + sqrt(c) exp(a c) - log(b) cos(c)
  auto f = [](const auto* x, auto* y) {
    using std::sin; using std::cos; using std::exp; using std::log; using std::sqrt;
    y[0] = sin(x[0]) * x[1] * x[1] + x[0] / x[1] + sqrt(x[2]) * exp(x[0] * x[2]) -
           log(x[1]) * cos(x[2]);
  };
  const double a = 0.3, b = 1.7, c = 0.8, w = 2.0;
  double y, hp[6];
  const double x[3] = {a, b, c};
  cosmos::dyn::value_and_weighted_hessian<3, 1>(f, x, &w, &y, hp);
  const double e = std::exp(a * c), s = std::sqrt(c);
  const double Haa = -std::sin(a) * b * b + s * c * c * e;
  const double Hba = 2 * std::cos(a) * b - 1 / (b * b);
  const double Hbb = 2 * std::sin(a) + 2 * a / (b * b * b) + std::cos(c) / (b * b);
  const double Hca = e * (0.5 / s) * c + s * e * (1 + a * c);
  const double Hcb = std::sin(c) / b;
  const double Hcc = -0.25 / (s * c) * e + 2 * (0.5 / s) * a * e + s * a * a * e + std::log(b) * std::cos(c);
  const double expect[6] = {Haa, Hba, Hbb, Hca, Hcb, Hcc};
  for (int t = 0; t < 6; ++t) EXPECT_NEAR(hp[t], w * expect[t], 1e-12 * (1 + std::abs(expect[t]))) << t;
  EXPECT_NEAR(y, std::sin(a) * b * b + a / b + s * e - std::log(b) * std::cos(c), 1e-14);
}

TEST(Dual2Test, KineticEnergyHessianInVelocityIsTheMassMatrix) {
  // KE = 1/2 qd^T D(q) qd, so d2 KE / dqd2 = D(q) exactly.
  const auto& m = robot().m;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-0.5, 0.5);
  double in[32];
  for (double& v : in) v = d(rng);
  auto ke = [&](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    cosmos::dyn::VecN<S> q, qd;
    for (int i = 0; i < 16; ++i) q(i) = S(in[i]), qd(i) = x[i];
    y[0] = cosmos::dyn::kinetic_energy(m, q, qd);
  };
  double y, hp[16 * 17 / 2];
  const double one = 1.0;
  cosmos::dyn::value_and_weighted_hessian<16, 1>(ke, in + 16, &one, &y, hp);
  cosmos::dyn::VecN<double> q = Eigen::Map<const Eigen::Matrix<double, 16, 1>>(in);
  cosmos::dyn::MatN<double> M;
  cosmos::dyn::mass_matrix(m, q, M);
  for (int i = 0, t = 0; i < 16; ++i)
    for (int j = 0; j <= i; ++j, ++t) EXPECT_NEAR(hp[t], M(i, j), 1e-12 * (1 + M.cwiseAbs().maxCoeff()));
}

TEST(GaitHessianTest, EverySetAndTheEnergyObjectiveMatchCentralDifferences) {
  GaitProblem gp(robot().m, robot().ex, tiny(2, "energy", false, 0.0));
  expect_hessian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 11), 12);
}

TEST(GaitHessianTest, MatchesOnSlopeWithSpeedObjectiveAndPeriodicity) {
  GaitProblem gp(robot().m, robot().ex, tiny(3, "speed_mse", true, 5.0));
  expect_hessian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 13), 14);
}

TEST(GaitHessianTest, ThreadedEvaluationsAreBitIdenticalToSerial) {
  GaitProblem gp(robot().m, robot().ex, tiny(3, "energy", false, 5.0));
  Problem& p = gp.nlp();
  const Eigen::VectorXd x = perturbed_guess(p, 17);
  Eigen::VectorXd lam = Eigen::VectorXd::LinSpaced(p.m(), -1.0, 1.0);
  auto values = [&](int threads) {
    p.set_threads(threads);
    std::vector<double> h(p.hess_nnz()), j(p.nnz());
    for (int rep = 0; rep < 2; ++rep) {  // the second call runs in the learned order
      p.hess_values(x.data(), 0.7, lam.data(), h.data());
      p.jac_values(x.data(), j.data());
    }
    return std::make_pair(h, j);
  };
  const auto serial = values(1), two = values(2), four = values(4);
  EXPECT_EQ(serial.first, two.first);
  EXPECT_EQ(serial.first, four.first);
  EXPECT_EQ(serial.second, two.second);
  EXPECT_EQ(serial.second, four.second);
  EXPECT_GT(Eigen::Map<const Eigen::VectorXd>(serial.first.data(), serial.first.size()).norm(), 0.0);
}

TEST(GaitHessianTest, HermiteSimpsonMatchesCentralDifferences) {
  GaitProblem gp(robot().m, robot().ex, tiny_hs(2, 5, "energy", false, 0.0));
  expect_hessian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 16), 17);
}

// lgl-q / lgl-q-qdd: the solver's problem's Hessian (T^T H T plus the substitution's own
// curvature in t_s) per set and for the objective, also on a slope with the speed
// objective and the periodicity rows.
TEST(GaitHessianTest, LglQMatchesCentralDifferences) {
  for (const char* kind : {"lgl-q", "lgl-q-qdd"}) {
    SCOPED_TRACE(kind);
    GaitProblem a(robot().m, robot().ex, testutil::tiny_lglq(kind, 2, 5, "energy", false, 0.0));
    expect_hessian_matches_fd(a.solver_nlp(), perturbed_guess(a.solver_nlp(), 18), 19);
    GaitProblem b(robot().m, robot().ex, testutil::tiny_lglq(kind, 3, 3, "speed_mse", true, 5.0));
    expect_hessian_matches_fd(b.solver_nlp(), perturbed_guess(b.solver_nlp(), 20), 21);
  }
}

TEST(GaitHessianTest, LglQThreadedEvaluationsAreBitIdenticalToSerial) {
  GaitProblem gp(robot().m, robot().ex, testutil::tiny_lglq("lgl-q", 2, 5, "energy", false, 5.0));
  Problem& p = gp.solver_nlp();
  const Eigen::VectorXd x = perturbed_guess(p, 22);
  const Eigen::VectorXd lam = Eigen::VectorXd::LinSpaced(p.m(), -1.0, 1.0);
  auto values = [&](int threads) {
    p.set_threads(threads);
    std::vector<double> h(p.hess_nnz());
    for (int rep = 0; rep < 2; ++rep) p.hess_values(x.data(), 0.7, lam.data(), h.data());
    return h;
  };
  const std::vector<double> serial = values(1);
  EXPECT_EQ(serial, values(2));
}

TEST(GaitHessianTest, IpoptSecondOrderDerivativeCheckerFindsNoErrors) {
  // One step: the checker evaluates the whole Hessian once per constraint row.
  GaitProblem gp(robot().m, robot().ex, tiny(1, "energy", false, 0.0));
  gp.nlp().set_initial_guess(perturbed_guess(gp.nlp(), 15));
  SolverOptions o;
  o.progress = false;
  o.hessian = "exact";
  o.derivative_test = "only-second-order";  // first order: test_gait_derivatives.cpp
  o.derivative_test_tol = 1e-4;
  const SolveResult r = solve(gp.nlp(), o);
  EXPECT_EQ(r.derivative_test_errors, 0) << r.status;
}

TEST(GaitHessianTest, ExactHessianRefusedWhenASetHasNoSecondDerivatives) {
  struct NoHess : ConstraintSet {
    NoHess() : ConstraintSet("no_hessian_set", 1) {}
    void eval(const double* x, double* g) const override { g[0] = x[0] * x[0]; }
    void structure(std::vector<Nz>* nz) const override { nz->push_back({0, 0}); }
    void jacobian(const double* x, double* v) const override { v[0] = 2 * x[0]; }
  };
  Problem p;
  p.add_variables("x", Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Constant(1, 1),
                  Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Ones(1));
  p.add_constraint(std::make_unique<NoHess>());
  p.finalize();
  EXPECT_FALSE(p.has_hessian());
  EXPECT_EQ(p.hessian_missing(), "no_hessian_set");
  SolverOptions o;
  o.progress = false;
  o.hessian = "exact";
  const SolveResult r = solve(p, o);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.status.find("no_hessian_set"), std::string::npos) << r.status;
}

// The regularisers' constant Hessians (costs/regularizer.cpp) against central differences
// of the gradient, each with the energy objective and every constraint set.
TEST(GaitHessianTest, EveryRegularizerMatchesCentralDifferences) {
  for (const char* kind : {"torque_rate", "joint_acceleration"}) {
    GaitProblem gp(robot().m, robot().ex, testutil::tiny_regularized(kind));
    SCOPED_TRACE(kind);
    expect_hessian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 31), 32);
  }
}

// eq. (27) divided by the duration (energy_per_time, costs/per_time_cost.hpp): its Hessian,
// with the t_s rows and columns it adds, against central differences of the gradient.
TEST(GaitHessianTest, EnergyPerTimeMatchesCentralDifferences) {
  GaitSpec g = tiny(2, "energy", false, 0.0);
  g.f.energy_per_time = true;
  GaitProblem gp(robot().m, robot().ex, g);
  expect_hessian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 41), 42);
}

// energy_form "rate": the closed-form power Hessian (level) and the per-leg passes of the
// CoG-velocity term (slope); "joint_power": its closed form. With every constraint set,
// against central differences.
TEST(GaitHessianTest, EnergyFormsMatchCentralDifferences) {
  for (const GaitSpec& g : testutil::tiny_energy_forms()) {
    GaitProblem gp(robot().m, robot().ex, g);
    SCOPED_TRACE(g.name);
    expect_hessian_matches_fd(gp.nlp(), perturbed_guess(gp.nlp(), 52), 53);
  }
}
