// The Hermite-Simpson transcription: its defects (exact for cubics, exact Jacobian and
// Hessian), its quadrature (exact for cubics), its interpolants (through the nodes, exact
// for cubic states / quadratic controls) and its derivative operator (the initial guess);
// and that the LGL scheme is still exactly make_lgl's.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hs_defect.hpp"
#include "lgl.hpp"
#include "transcription.hpp"

using namespace cosmos::opt;

namespace {

constexpr int kW = HsDefectSet::kW;

// y_j(t) = sum_p c(j, p) t^p and its time derivative, one row of c per component.
double poly(const Eigen::MatrixXd& c, int j, double t) {
  double s = 0;
  for (int p = static_cast<int>(c.cols()) - 1; p >= 0; --p) s = s * t + c(j, p);
  return s;
}
double dpoly(const Eigen::MatrixXd& c, int j, double t) {
  double s = 0;
  for (int p = static_cast<int>(c.cols()) - 1; p >= 1; --p) s = s * t + p * c(j, p);
  return s;
}

// x = [ts, y (n x 16), dy (n x 16)] sampled from the polynomial at the HS node times.
struct Layout {
  int n;
  int ts = 0, y = 1, dy;
  explicit Layout(int nodes) : n(nodes), dy(1 + nodes * kW) {}
  int size() const { return 1 + 2 * n * kW; }
};
Eigen::VectorXd sample(const Layout& L, const Transcription& tr, double ts, const Eigen::MatrixXd& c) {
  Eigen::VectorXd x(L.size());
  x(L.ts) = ts;
  for (int k = 0; k < L.n; ++k) {
    const double t = 0.5 * ts * (tr.tau(k) + 1);
    for (int j = 0; j < kW; ++j) {
      x(L.y + kW * k + j) = poly(c, j, t);
      x(L.dy + kW * k + j) = dpoly(c, j, t);
    }
  }
  return x;
}
Eigen::MatrixXd random_coeffs(int degree, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-2, 2);
  Eigen::MatrixXd c(kW, degree + 1);
  for (int i = 0; i < c.size(); ++i) c.data()[i] = d(rng);
  return c;
}
Eigen::VectorXd residual(const ConstraintSet& set, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(set.rows());
  set.eval(x.data(), g.data());
  return g;
}

}  // namespace

TEST(HermiteSimpsonDefectTest, VanishOnACubicTrajectoryAndNotOnAQuartic) {
  for (int n : {3, 5, 9, 15}) {
    const Transcription tr = make_transcription("hermite-simpson", n);
    const Layout L(n);
    const HsDefectSet set("hs", n, tr.interval_dtau(), L.ts, L.y, L.dy, 1.0);
    ASSERT_EQ(set.rows(), (n - 1) * kW);
    const Eigen::VectorXd cubic = sample(L, tr, 0.37, random_coeffs(3, n));
    EXPECT_LT(residual(set, cubic).cwiseAbs().maxCoeff(), 1e-12) << "n = " << n;
    // Scaled so the quartic term matters over 0.37 s: HS is not exact for it.
    Eigen::MatrixXd c4 = random_coeffs(4, 100 + n);
    c4.col(4).setConstant(200.0);
    EXPECT_GT(residual(set, sample(L, tr, 0.37, c4)).cwiseAbs().maxCoeff(), 1e-4) << "n = " << n;
  }
}

TEST(HermiteSimpsonDefectTest, JacobianAndHessianMatchCentralDifferences) {
  const int n = 7;
  const Transcription tr = make_transcription("hermite-simpson", n);
  const Layout L(n);
  const HsDefectSet set("hs", n, tr.interval_dtau(), L.ts, L.y, L.dy, 2.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  Eigen::VectorXd x0(L.size()), lam(set.rows());
  for (int i = 0; i < x0.size(); ++i) x0(i) = 3 * d(rng);
  x0(L.ts) = 0.41;
  for (int i = 0; i < lam.size(); ++i) lam(i) = d(rng);
  // Dense exact Jacobian from the pattern.
  std::vector<Nz> nz;
  set.structure(&nz);
  std::vector<double> v(nz.size());
  set.jacobian(x0.data(), v.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(set.rows(), L.size());
  for (size_t e = 0; e < nz.size(); ++e) J(nz[e].first, nz[e].second) += v[e];
  // Dense exact Hessian of lam . g (symmetric).
  std::vector<Nz> hz;
  ASSERT_TRUE(set.hessian_structure(&hz));
  std::vector<double> hv(hz.size());
  set.hessian(x0.data(), lam.data(), hv.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(L.size(), L.size());
  for (size_t e = 0; e < hz.size(); ++e) {
    H(hz[e].first, hz[e].second) += hv[e];
    if (hz[e].first != hz[e].second) H(hz[e].second, hz[e].first) += hv[e];
  }
  Eigen::MatrixXd Jfd(set.rows(), L.size()), Hfd(L.size(), L.size());
  for (int c = 0; c < L.size(); ++c) {
    const double h = 1e-6;
    Eigen::VectorXd xp = x0, xm = x0;
    xp(c) += h;
    xm(c) -= h;
    Jfd.col(c) = (residual(set, xp) - residual(set, xm)) / (2 * h);
    // Column c of d/dx (lam^T J): central differences of the exact Jacobian.
    std::vector<double> vp(nz.size()), vm(nz.size());
    set.jacobian(xp.data(), vp.data());
    set.jacobian(xm.data(), vm.data());
    Eigen::VectorXd col = Eigen::VectorXd::Zero(L.size());
    for (size_t e = 0; e < nz.size(); ++e) col(nz[e].second) += lam(nz[e].first) * (vp[e] - vm[e]) / (2 * h);
    Hfd.col(c) = col;
  }
  EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((H - Hfd).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_GT(H.cwiseAbs().maxCoeff(), 0.01);  // the ts x dy terms are there
}

TEST(HermiteSimpsonQuadratureTest, IntegratesCubicsExactlyAndNotQuartics) {
  for (int n : {3, 5, 9, 21}) {
    const Transcription tr = make_transcription("hermite-simpson", n);
    EXPECT_NEAR(tr.w.sum(), 2.0, 1e-14);
    for (int p = 0; p <= 3; ++p) {
      const double exact = (p % 2 == 0) ? 2.0 / (p + 1) : 0.0;
      EXPECT_NEAR(tr.w.dot(tr.tau.array().pow(p).matrix()), exact, 1e-14) << "n " << n << " p " << p;
    }
    EXPECT_GT(std::abs(tr.w.dot(tr.tau.array().pow(4).matrix()) - 0.4), 1e-6) << "n " << n;
  }
}

TEST(HermiteSimpsonInterpolationTest, StatesPassThroughKnotsAndMidpointsAndAreExactForCubics) {
  const int n = 9;
  const Transcription tr = make_transcription("hermite-simpson", n);
  const Eigen::MatrixXd c = random_coeffs(3, 3);
  // In tau: y(tau) and dy/dtau at the nodes, component 0.
  Eigen::VectorXd y(n), dy(n);
  for (int k = 0; k < n; ++k) y(k) = poly(c, 0, tr.tau(k)), dy(k) = dpoly(c, 0, tr.tau(k));
  Eigen::VectorXd a, b;
  for (int k = 0; k < n; ++k) {  // nodes: knots (even k) and midpoints (odd k)
    tr.state_basis(tr.tau(k), &a, &b);
    EXPECT_NEAR(a.dot(y) + b.dot(dy), y(k), 1e-13) << "node " << k;
  }
  for (double t = -1; t <= 1.0001; t += 0.0137) {
    tr.state_basis(std::min(t, 1.0), &a, &b);
    EXPECT_NEAR(a.dot(y) + b.dot(dy), poly(c, 0, std::min(t, 1.0)), 1e-12) << "tau " << t;
  }
  // Not Lagrange through all nodes: a quartic is not reproduced between the nodes.
  Eigen::MatrixXd c4 = Eigen::MatrixXd::Zero(kW, 5);
  c4(0, 4) = 1;
  for (int k = 0; k < n; ++k) y(k) = poly(c4, 0, tr.tau(k)), dy(k) = dpoly(c4, 0, tr.tau(k));
  tr.state_basis(-0.9, &a, &b);
  EXPECT_GT(std::abs(a.dot(y) + b.dot(dy) - std::pow(0.9, 4)), 1e-5);
}

TEST(HermiteSimpsonInterpolationTest, ControlsAreQuadraticPerIntervalThroughTheNodes) {
  const int n = 9;
  const Transcription tr = make_transcription("hermite-simpson", n);
  Eigen::VectorXd u(n);
  for (int k = 0; k < n; ++k) u(k) = std::sin(3 * tr.tau(k));
  for (int k = 0; k < n; ++k) EXPECT_NEAR(tr.control_basis(tr.tau(k)).dot(u), u(k), 1e-14);
  Eigen::MatrixXd c = random_coeffs(2, 5);
  for (int k = 0; k < n; ++k) u(k) = poly(c, 0, tr.tau(k));
  for (double t = -1; t <= 1.0; t += 0.031) EXPECT_NEAR(tr.control_basis(t).dot(u), poly(c, 0, t), 1e-13);
  // Local: a node two intervals away does not move u inside the first interval.
  EXPECT_EQ(tr.control_basis(-0.8)(6), 0.0);
}

TEST(HermiteSimpsonDerivativeOperatorTest, SatisfiesTheDefectsAndIsExactForCubics) {
  for (int n : {5, 9, 13}) {
    const Transcription tr = make_transcription("hermite-simpson", n);
    const Layout L(n);
    const HsDefectSet set("hs", n, tr.interval_dtau(), L.ts, L.y, L.dy, 1.0);
    const double ts = 0.33;
    Eigen::VectorXd x(L.size());
    x(L.ts) = ts;
    std::mt19937 rng(n);
    std::uniform_real_distribution<double> d(-1, 1);
    Eigen::MatrixXd Y(kW, n);  // any node values: dy = (2/ts) Y D^T must satisfy the rows
    for (int i = 0; i < Y.size(); ++i) Y.data()[i] = d(rng);
    const Eigen::MatrixXd DY = (2.0 / ts) * Y * tr.D.transpose();
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < kW; ++j) x(L.y + kW * k + j) = Y(j, k), x(L.dy + kW * k + j) = DY(j, k);
    EXPECT_LT(residual(set, x).cwiseAbs().maxCoeff(), 1e-11) << "n " << n;
    const Eigen::MatrixXd c = random_coeffs(3, 50 + n);
    for (int k = 0; k < n; ++k) {
      double dk = 0;
      for (int i = 0; i < n; ++i) dk += tr.D(k, i) * poly(c, 0, tr.tau(i));
      EXPECT_NEAR(dk, dpoly(c, 0, tr.tau(k)), 1e-10) << "n " << n << " node " << k;
    }
  }
}

TEST(TranscriptionTest, LglSchemeIsExactlyMakeLgl) {
  const Lgl l = make_lgl(9);
  const Transcription tr = make_transcription("lgl", 9);
  EXPECT_TRUE(tr.kind == TranscriptionKind::kLgl);
  EXPECT_EQ((tr.tau - l.tau).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((tr.w - l.w).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((tr.D - l.D).cwiseAbs().maxCoeff(), 0.0);
  Eigen::VectorXd a, b;
  tr.state_basis(0.3, &a, &b);
  EXPECT_EQ(b.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(a.sum(), 1.0, 1e-14);
}

TEST(TranscriptionTest, RejectsUnknownKindAndEvenHermiteSimpsonNodeCounts) {
  EXPECT_THROW(make_transcription("trapezoid", 9), std::invalid_argument);
  EXPECT_THROW(make_transcription("hermite-simpson", 8), std::invalid_argument);
  EXPECT_THROW(make_transcription("hermite-simpson", 1), std::invalid_argument);
}
