#include "lgl.hpp"

#include <cmath>
#include <stdexcept>

namespace cosmos::opt {

double legendre(int n, double x) {
  if (n == 0) return 1.0;
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

// P'_n(x) and P''_n(x) from the Legendre ODE, valid for |x| < 1.
static void legendre_derivs(int n, double x, double* d1, double* d2) {
  const double pn = legendre(n, x), pn1 = legendre(n - 1, x);
  const double s = 1.0 - x * x;
  *d1 = n * (pn1 - x * pn) / s;
  *d2 = (2.0 * x * (*d1) - n * (n + 1.0) * pn) / s;
}

Lgl make_lgl(int n) {
  if (n < 2) throw std::invalid_argument("LGL needs at least 2 nodes");
  Lgl r;
  r.tau.resize(n);
  r.w.resize(n);
  r.D.setZero(n, n);
  const int m = n - 1;  // polynomial degree
  r.tau(0) = -1.0;
  r.tau(m) = 1.0;
  for (int k = 1; k < m; ++k) {
    double x = -std::cos(M_PI * k / m);
    for (int it = 0; it < 100; ++it) {
      double d1, d2;
      legendre_derivs(m, x, &d1, &d2);
      const double dx = d1 / d2;
      x -= dx;
      if (std::abs(dx) < 1e-15) break;
    }
    r.tau(k) = x;
  }
  Eigen::VectorXd p(n);
  for (int k = 0; k < n; ++k) {
    p(k) = legendre(m, r.tau(k));
    r.w(k) = 2.0 / (n * (n - 1.0) * p(k) * p(k));
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      if (k != i) r.D(k, i) = p(k) / (p(i) * (r.tau(k) - r.tau(i)));
  r.D(0, 0) = -n * (n - 1.0) / 4.0;
  r.D(m, m) = n * (n - 1.0) / 4.0;
  return r;
}

}  // namespace cosmos::opt
