// Legendre-Gauss-Lobatto (LGL) nodes, quadrature weights and differentiation
// matrix on tau in [-1, 1] (paper eqs. 21-27).
#pragma once

#include <Eigen/Dense>

namespace cosmos::opt {

struct Lgl {
  Eigen::VectorXd tau;  // N nodes, ascending, tau(0) = -1, tau(N-1) = +1
  Eigen::VectorXd w;    // N quadrature weights, sum = 2
  Eigen::MatrixXd D;    // N x N: (D x)(k) = dx/dtau at tau_k for polynomials of degree <= N-1
};

// Legendre polynomial P_n(x) (three-term recurrence).
double legendre(int n, double x);

// LGL scheme with n >= 2 nodes. Nodes: +-1 and the roots of P'_{n-1}, found by
// Newton's method from Chebyshev-Gauss-Lobatto starting points.
Lgl make_lgl(int n);

}  // namespace cosmos::opt
