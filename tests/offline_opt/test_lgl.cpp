#include <gtest/gtest.h>

#include <cmath>

#include "lgl.hpp"

using cosmos::opt::make_lgl;

namespace {
double poly(const Eigen::VectorXd& c, double x) {
  double s = 0;
  for (int i = c.size() - 1; i >= 0; --i) s = s * x + c(i);
  return s;
}
double dpoly(const Eigen::VectorXd& c, double x) {
  double s = 0;
  for (int i = c.size() - 1; i >= 1; --i) s = s * x + i * c(i);
  return s;
}
}  // namespace

TEST(LglTest, NodesAreSymmetricAscendingAndIncludeEndpoints) {
  for (int n = 2; n <= 21; ++n) {
    const auto l = make_lgl(n);
    EXPECT_DOUBLE_EQ(l.tau(0), -1.0);
    EXPECT_DOUBLE_EQ(l.tau(n - 1), 1.0);
    for (int k = 0; k + 1 < n; ++k) EXPECT_LT(l.tau(k), l.tau(k + 1));
    for (int k = 0; k < n; ++k) EXPECT_NEAR(l.tau(k), -l.tau(n - 1 - k), 1e-14);
    EXPECT_NEAR(l.w.sum(), 2.0, 1e-13);
  }
}

TEST(LglTest, InteriorNodesAreRootsOfLegendreDerivative) {
  const int n = 9;
  const auto l = make_lgl(n);
  for (int k = 1; k < n - 1; ++k) {  // P'_{n-1}(x) ~ (P_{n-1}(x+h) - P_{n-1}(x-h)) / 2h
    const double h = 1e-6, x = l.tau(k);
    const double d = (cosmos::opt::legendre(n - 1, x + h) - cosmos::opt::legendre(n - 1, x - h)) / (2 * h);
    EXPECT_NEAR(d, 0.0, 1e-6);
  }
}

TEST(LglTest, DifferentiationMatrixIsExactUpToDegreeNMinus1) {
  for (int n : {3, 5, 9, 13}) {
    const auto l = make_lgl(n);
    for (int deg = 0; deg <= n - 1; ++deg) {
      Eigen::VectorXd c = Eigen::VectorXd::Zero(deg + 1);
      for (int i = 0; i <= deg; ++i) c(i) = std::sin(1.0 + i);  // arbitrary coefficients
      Eigen::VectorXd f(n), df(n);
      for (int k = 0; k < n; ++k) f(k) = poly(c, l.tau(k)), df(k) = dpoly(c, l.tau(k));
      EXPECT_LT((l.D * f - df).cwiseAbs().maxCoeff(), 1e-10) << "n=" << n << " deg=" << deg;
    }
  }
}

TEST(LglTest, DifferentiationMatrixIsNotExactAtDegreeN) {
  const int n = 7;
  const auto l = make_lgl(n);
  Eigen::VectorXd f(n), df(n);
  for (int k = 0; k < n; ++k) f(k) = std::pow(l.tau(k), n), df(k) = n * std::pow(l.tau(k), n - 1);
  EXPECT_GT((l.D * f - df).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(LglTest, QuadratureIsExactUpToDegree2NMinus3) {
  for (int n : {3, 5, 9, 13}) {
    const auto l = make_lgl(n);
    for (int deg = 0; deg <= 2 * n - 3; ++deg) {
      double q = 0;
      for (int k = 0; k < n; ++k) q += l.w(k) * std::pow(l.tau(k), deg);
      const double exact = (deg % 2) ? 0.0 : 2.0 / (deg + 1);
      EXPECT_NEAR(q, exact, 1e-12) << "n=" << n << " deg=" << deg;
    }
    if (n > 5) continue;  // degree 2N-2 is not integrated exactly by LGL
    double q = 0;
    for (int k = 0; k < n; ++k) q += l.w(k) * std::pow(l.tau(k), 2 * n - 2);
    EXPECT_GT(std::abs(q - 2.0 / (2 * n - 1)), 1e-9);
  }
}

TEST(LglTest, RejectsFewerThanTwoNodes) { EXPECT_THROW(make_lgl(1), std::invalid_argument); }
