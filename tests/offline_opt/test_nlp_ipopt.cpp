// The NLP scaffold on a known problem (Hock-Schittkowski 71) through the real Ipopt.
#include <gtest/gtest.h>

#include "ipopt_adapter.hpp"
#include "nlp.hpp"

using namespace cosmos::opt;

namespace {

// g0 = x0 x1 x2 x3 >= 25, g1 = sum x^2 = 40. `wrong` corrupts one Jacobian entry.
class Hs71Cons : public ConstraintSet {
 public:
  explicit Hs71Cons(bool wrong) : ConstraintSet("hs71", 2), wrong_(wrong) {}
  void bounds(double* lb, double* ub) const override {
    lb[0] = 25, ub[0] = kInf, lb[1] = ub[1] = 40;
  }
  void eval(const double* x, double* g) const override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
  void structure(std::vector<Nz>* nz) const override {
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c) nz->push_back({r, c});
  }
  void jacobian(const double* x, double* v) const override {
    v[0] = x[1] * x[2] * x[3], v[1] = x[0] * x[2] * x[3], v[2] = x[0] * x[1] * x[3],
    v[3] = x[0] * x[1] * x[2];
    for (int c = 0; c < 4; ++c) v[4 + c] = 2 * x[c];
    if (wrong_) v[5] *= 1.5;
  }

 private:
  bool wrong_;
};

class Hs71Cost : public CostTerm {
 public:
  Hs71Cost() : CostTerm("hs71") {}
  double value(const double* x) const override {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void add_gradient(const double* x, double* g) const override {
    g[0] += x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] += x[0] * x[3];
    g[2] += x[0] * x[3] + 1;
    g[3] += x[0] * (x[0] + x[1] + x[2]);
  }
};

Problem hs71(bool wrong) {
  Problem p;
  p.add_variables("x", Eigen::Vector4d::Constant(1), Eigen::Vector4d::Constant(5),
                  Eigen::Vector4d(1, 5, 5, 1), Eigen::Vector4d::Ones());
  p.add_constraint(std::make_unique<Hs71Cons>(wrong));
  p.add_cost(std::make_unique<Hs71Cost>());
  p.finalize();
  return p;
}

}  // namespace

TEST(NlpIpoptTest, SolvesHs71ToItsKnownOptimum) {
  Problem p = hs71(false);
  SolverOptions o;
  o.progress = false;
  o.hessian = "limited-memory";
  const SolveResult r = solve(p, o);
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_NEAR(r.objective, 17.0140173, 1e-5);
  EXPECT_NEAR(r.x(0), 1.0, 1e-5);
  EXPECT_NEAR(r.x(2), 3.82115, 1e-4);
  EXPECT_LT(r.max_violation, 1e-6);
}

TEST(NlpIpoptTest, DerivativeCheckerPassesCorrectAndFlagsWrongJacobian) {
  SolverOptions o;
  o.progress = false;
  o.derivative_test = "first-order";
  EXPECT_EQ(solve(hs71(false), o).derivative_test_errors, 0);
  EXPECT_GT(solve(hs71(true), o).derivative_test_errors, 0);
}

TEST(NlpIpoptTest, LinearSetRowsAndMaxViolationNameTheSet) {
  Problem p;
  p.add_variables("v", Eigen::Vector2d::Constant(-10), Eigen::Vector2d::Constant(10),
                  Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  auto lin = std::make_unique<LinearSet>("sum");
  lin->add_row({{0, 1.0}, {1, 2.0}}, 3.0, 3.0);
  p.add_constraint(std::move(lin));
  p.finalize();
  EXPECT_EQ(p.m(), 1);
  EXPECT_EQ(p.nnz(), 2);
  const double x[2] = {1.0, 0.5};
  std::string worst;
  EXPECT_NEAR(p.max_violation(x, &worst), 1.0, 1e-15);
  EXPECT_EQ(worst, "sum");
  const double y[2] = {11.0, -4.0};
  EXPECT_NEAR(p.max_violation(y, &worst), 1.0, 1e-15);
  EXPECT_EQ(worst, "bounds:v");
}
