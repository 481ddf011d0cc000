#include "transcription.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lgl.hpp"

namespace cosmos::opt {
namespace {

Transcription lgl_scheme(int n) {
  const Lgl l = make_lgl(n);
  Transcription t;
  t.kind = TranscriptionKind::kLgl;
  t.tau = l.tau;
  t.w = l.w;
  t.D = l.D;
  return t;
}

// D for HS: dy/dtau at the nodes solving the N-1 defect rows (tau units, see hs_defect.hpp)
//   Simpson  (y_{k+2} - y_k) / dt             = (y'_k + 4 y'_{k+1} + y'_{k+2}) / 6
//   Hermite  (y_{k+1} - (y_k + y_{k+2})/2) / dt = (y'_k - y'_{k+2}) / 8
// plus y'_0 from the one-sided cubic (N >= 5) or quadratic (N = 3) through the first nodes.
Eigen::MatrixXd hs_derivative_operator(int n, double dt) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n), R = Eigen::MatrixXd::Zero(n, n);
  const double h = dt / 2;  // node spacing
  M(0, 0) = 1;
  if (n >= 5)
    R.row(0).head(4) << -11 / (6 * h), 18 / (6 * h), -9 / (6 * h), 2 / (6 * h);
  else
    R.row(0).head(3) << -3 / (2 * h), 4 / (2 * h), -1 / (2 * h);
  for (int i = 0; i < (n - 1) / 2; ++i) {
    const int k = 2 * i, rs = 1 + 2 * i, rh = rs + 1;
    M(rs, k) = 1.0 / 6, M(rs, k + 1) = 4.0 / 6, M(rs, k + 2) = 1.0 / 6;
    R(rs, k) = -1 / dt, R(rs, k + 2) = 1 / dt;
    M(rh, k) = 1.0 / 8, M(rh, k + 2) = -1.0 / 8;
    R(rh, k) = -0.5 / dt, R(rh, k + 1) = 1 / dt, R(rh, k + 2) = -0.5 / dt;
  }
  return M.fullPivLu().solve(R);
}

Transcription hs_scheme(int n) {
  if (n < 3 || n % 2 == 0)
    throw std::invalid_argument("Hermite-Simpson needs an odd number of nodes >= 3");
  Transcription t;
  t.kind = TranscriptionKind::kHermiteSimpson;
  t.tau.resize(n);
  for (int k = 0; k < n; ++k) t.tau(k) = -1.0 + 2.0 * k / (n - 1);
  t.tau(n - 1) = 1.0;
  const double dt = t.interval_dtau();
  t.w.setZero(n);
  for (int i = 0; i < t.intervals(); ++i) {  // composite Simpson
    t.w(2 * i) += dt / 6;
    t.w(2 * i + 1) += 4 * dt / 6;
    t.w(2 * i + 2) += dt / 6;
  }
  t.D = hs_derivative_operator(n, dt);
  return t;
}

// HS: the interval holding tau (clamped) and the local coordinate s in [0, 1].
int hs_interval(const Transcription& t, double tau, double* s) {
  const double dt = t.interval_dtau();
  const int i = std::clamp(static_cast<int>(std::floor((tau + 1.0) / dt)), 0, t.intervals() - 1);
  *s = (tau - t.tau(2 * i)) / dt;
  return i;
}

}  // namespace

Eigen::VectorXd lagrange_basis(const Eigen::VectorXd& nodes, double tau) {
  const int n = static_cast<int>(nodes.size());
  Eigen::VectorXd l = Eigen::VectorXd::Ones(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i) l(i) *= (tau - nodes(j)) / (nodes(i) - nodes(j));
  return l;
}

void Transcription::state_basis(double t, Eigen::VectorXd* a, Eigen::VectorXd* b) const {
  if (kind == TranscriptionKind::kLgl) {
    *a = lagrange_basis(tau, t);
    b->setZero(nodes());
    return;
  }
  double s;
  const int k = 2 * hs_interval(*this, t, &s);
  const double dt = interval_dtau(), s2 = s * s, s3 = s2 * s;
  a->setZero(nodes());
  b->setZero(nodes());
  (*a)(k) = 2 * s3 - 3 * s2 + 1;
  (*a)(k + 2) = -2 * s3 + 3 * s2;
  (*b)(k) = dt * (s3 - 2 * s2 + s);
  (*b)(k + 2) = dt * (s3 - s2);
}

Eigen::VectorXd Transcription::control_basis(double t) const {
  if (kind == TranscriptionKind::kLgl) return lagrange_basis(tau, t);
  double s;
  const int k = 2 * hs_interval(*this, t, &s);
  Eigen::VectorXd l = Eigen::VectorXd::Zero(nodes());
  l(k) = 2 * (s - 0.5) * (s - 1);
  l(k + 1) = -4 * s * (s - 1);
  l(k + 2) = 2 * s * (s - 0.5);
  return l;
}

Transcription make_transcription(const std::string& kind, int n) {
  if (kind == "lgl") return lgl_scheme(n);
  if (kind == "lgl-q" || kind == "lgl-q-qdd") {
    Transcription t = lgl_scheme(n);
    t.substituted = kind == "lgl-q" ? 2 : 1;
    return t;
  }
  if (kind == "hermite-simpson") return hs_scheme(n);
  throw std::invalid_argument("unknown transcription \"" + kind + "\"");
}

}  // namespace cosmos::opt
