// The per-step collocation scheme: where the N nodes of a step sit on tau in [-1, 1]
// (t = t_s (tau + 1) / 2), how integrals over the step are taken (objective, motor work),
// and how the node values are interpolated between the nodes (export, plots, accuracy
// check). Two schemes, same variables and node count (README "Transcription"):
//   LGL: Legendre-Gauss-Lobatto nodes, global Lagrange polynomial, LGL quadrature;
//   Hermite-Simpson (separated form): uniform nodes, even indices knots, odd indices the
//     interval midpoints; piecewise cubic Hermite states, piecewise quadratic controls,
//     composite Simpson quadrature.
// The defect constraints themselves are LglDefectSet (gait_problem.cpp) and HsDefectSet
// (hs_defect.hpp).
#pragma once

#include <Eigen/Dense>
#include <string>

namespace cosmos::opt {

enum class TranscriptionKind { kLgl, kHermiteSimpson };

struct Transcription {
  TranscriptionKind kind = TranscriptionKind::kLgl;
  Eigen::VectorXd tau;  // N nodes, ascending, tau(0) = -1, tau(N-1) = +1
  Eigen::VectorXd w;    // N quadrature weights on [-1, 1], sum = 2
  // N x N: dy/dtau at the nodes from y at the nodes, such that (y, (2/t_s) D y) satisfies
  // the scheme's defects exactly (the initial guess uses it). LGL: the differentiation
  // matrix. HS: the defect rows plus a one-sided start derivative (exact for cubics, N >= 5).
  Eigen::MatrixXd D;
  // How many of q̇, q̈ are not variables but (2/t_s) D q and (2/t_s)^2 D^2 q ("lgl-q": 2,
  // "lgl-q-qdd": 1, else 0). The problem is then solved over fewer variables (the defects
  // they satisfy identically drop out; GaitProblem::solver_nlp), the layout of solutions
  // stays the one with q̇, q̈.
  int substituted = 0;

  int nodes() const { return static_cast<int>(tau.size()); }
  // Hermite-Simpson: number of intervals (N-1)/2 and their length in tau, 4 / (N-1).
  int intervals() const { return (nodes() - 1) / 2; }
  double interval_dtau() const { return 2.0 / intervals(); }

  // State interpolant at tau: y(tau) = a . y_nodes + b . (dy/dtau)_nodes (N each).
  // LGL: the Lagrange basis, b = 0. HS: cubic Hermite on the knots of tau's interval.
  void state_basis(double tau, Eigen::VectorXd* a, Eigen::VectorXd* b) const;
  // Control (u, lambda) interpolant at tau: u(tau) = l . u_nodes (N). LGL: Lagrange;
  // HS: the quadratic through knot, midpoint and knot of tau's interval.
  Eigen::VectorXd control_basis(double tau) const;
};

// "lgl", "lgl-q", "lgl-q-qdd" or "hermite-simpson" with n nodes (n >= 2 for LGL; odd
// n >= 3 for HS).
// Throws std::invalid_argument otherwise.
Transcription make_transcription(const std::string& kind, int n);

// Lagrange basis of `nodes` at tau (N).
Eigen::VectorXd lagrange_basis(const Eigen::VectorXd& nodes, double tau);

}  // namespace cosmos::opt
