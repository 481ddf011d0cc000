// Forward-mode dual numbers with a compile-time number of directions, for exact first
// derivatives of the dynamics: x = v + sum_k d[k] e_k, with e_k e_l = 0. A Dual<N> is
// plain old data (no heap), so a per-node constraint block with N local variables is
// differentiated in one evaluation. Works inside fixed-size Eigen matrices.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace cosmos {
namespace dyn {

template <int N>
struct Dual {
  static_assert(N >= 1, "Dual needs at least one direction");
  alignas(16) double d[N];  // directional derivatives (aligned for SSE2 loads)
  double v;                 // value

  struct NoInit {};
  Dual() : v(0) { zero_d(); }
  explicit Dual(NoInit) {}  // uninitialised: for results that are filled right away
  Dual(double x) : v(x) { zero_d(); }  // NOLINT: implicit, so constants mix freely
  /// A variable: value x, derivative 1 in direction k (0 <= k < N).
  static Dual variable(double x, int k) { Dual r(x); r.d[k] = 1.0; return r; }

  void zero_d() { for (int k = 0; k < N; ++k) d[k] = 0.0; }

  Dual& operator+=(const Dual& b) { v += b.v; for (int k = 0; k < N; ++k) d[k] += b.d[k]; return *this; }
  Dual& operator-=(const Dual& b) { v -= b.v; for (int k = 0; k < N; ++k) d[k] -= b.d[k]; return *this; }
  Dual& operator*=(const Dual& b) {
    for (int k = 0; k < N; ++k) d[k] = d[k] * b.v + v * b.d[k];
    v *= b.v;
    return *this;
  }
  Dual& operator/=(const Dual& b) {
    const double inv = 1.0 / b.v, r = v * inv;
    for (int k = 0; k < N; ++k) d[k] = (d[k] - r * b.d[k]) * inv;
    v = r;
    return *this;
  }
  Dual& operator+=(double b) { v += b; return *this; }
  Dual& operator-=(double b) { v -= b; return *this; }
  Dual& operator*=(double b) { v *= b; for (int k = 0; k < N; ++k) d[k] *= b; return *this; }
  Dual& operator/=(double b) { return *this *= (1.0 / b); }
};

// --- arithmetic ---------------------------------------------------------------------
template <int N> inline Dual<N> operator+(const Dual<N>& a) { return a; }
template <int N> inline Dual<N> operator-(const Dual<N>& a) {
  Dual<N> r{typename Dual<N>::NoInit()}; r.v = -a.v; for (int k = 0; k < N; ++k) r.d[k] = -a.d[k]; return r;
}
// Binary operations write their result in one pass (no copy-then-update).
#define COSMOS_DUAL_BINARY(op, value_expr, deriv_expr, A, B)                \
  template <int N> inline Dual<N> operator op(A a, B b) {                  \
    Dual<N> r{typename Dual<N>::NoInit()};                                  \
    for (int k = 0; k < N; ++k) r.d[k] = deriv_expr;                        \
    r.v = value_expr;                                                       \
    return r;                                                               \
  }
COSMOS_DUAL_BINARY(+, a.v + b.v, a.d[k] + b.d[k], const Dual<N>&, const Dual<N>&)
COSMOS_DUAL_BINARY(-, a.v - b.v, a.d[k] - b.d[k], const Dual<N>&, const Dual<N>&)
COSMOS_DUAL_BINARY(*, a.v * b.v, a.d[k] * b.v + a.v * b.d[k], const Dual<N>&, const Dual<N>&)
COSMOS_DUAL_BINARY(+, a.v + b, a.d[k], const Dual<N>&, double)
COSMOS_DUAL_BINARY(+, a + b.v, b.d[k], double, const Dual<N>&)
COSMOS_DUAL_BINARY(-, a.v - b, a.d[k], const Dual<N>&, double)
COSMOS_DUAL_BINARY(-, a - b.v, -b.d[k], double, const Dual<N>&)
COSMOS_DUAL_BINARY(*, a.v * b, a.d[k] * b, const Dual<N>&, double)
COSMOS_DUAL_BINARY(*, a * b.v, a * b.d[k], double, const Dual<N>&)
#undef COSMOS_DUAL_BINARY
template <int N> inline Dual<N> operator/(Dual<N> a, const Dual<N>& b) { return a /= b; }
template <int N> inline Dual<N> operator/(const Dual<N>& a, double b) { return a * (1.0 / b); }
template <int N> inline Dual<N> operator/(double a, const Dual<N>& b) {
  Dual<N> r{typename Dual<N>::NoInit()}; r.v = a / b.v;
  const double s = -r.v / b.v;
  for (int k = 0; k < N; ++k) r.d[k] = s * b.d[k];
  return r;
}

// --- comparisons act on the value -------------------------------------------------------
#define COSMOS_DUAL_CMP(op)                                                                  \
  template <int N> inline bool operator op(const Dual<N>& a, const Dual<N>& b) { return a.v op b.v; } \
  template <int N> inline bool operator op(const Dual<N>& a, double b) { return a.v op b; }          \
  template <int N> inline bool operator op(double a, const Dual<N>& b) { return a op b.v; }
COSMOS_DUAL_CMP(<)
COSMOS_DUAL_CMP(<=)
COSMOS_DUAL_CMP(>)
COSMOS_DUAL_CMP(>=)
COSMOS_DUAL_CMP(==)
COSMOS_DUAL_CMP(!=)
#undef COSMOS_DUAL_CMP

// --- elementary functions (chain rule: f(v) + f'(v) d) ----------------------------------
namespace detail {
template <int N> inline Dual<N> chain(const Dual<N>& a, double f, double df) {
  Dual<N> r{typename Dual<N>::NoInit()}; r.v = f; for (int k = 0; k < N; ++k) r.d[k] = df * a.d[k]; return r;
}
}  // namespace detail
template <int N> inline Dual<N> sin(const Dual<N>& a) { return detail::chain(a, std::sin(a.v), std::cos(a.v)); }
template <int N> inline Dual<N> cos(const Dual<N>& a) { return detail::chain(a, std::cos(a.v), -std::sin(a.v)); }
template <int N> inline Dual<N> tan(const Dual<N>& a) {
  const double t = std::tan(a.v); return detail::chain(a, t, 1.0 + t * t);
}
template <int N> inline Dual<N> exp(const Dual<N>& a) { const double e = std::exp(a.v); return detail::chain(a, e, e); }
template <int N> inline Dual<N> log(const Dual<N>& a) { return detail::chain(a, std::log(a.v), 1.0 / a.v); }
/// sqrt: the derivative at 0 is +inf, as in exact arithmetic; avoid sqrt(0) in constraints.
template <int N> inline Dual<N> sqrt(const Dual<N>& a) {
  const double s = std::sqrt(a.v); return detail::chain(a, s, 0.5 / s);
}
template <int N> inline Dual<N> abs(const Dual<N>& a) { return a.v < 0 ? -a : a; }
template <int N> inline Dual<N> fabs(const Dual<N>& a) { return abs(a); }
template <int N> inline Dual<N> pow(const Dual<N>& a, double p) {
  const double f = std::pow(a.v, p); return detail::chain(a, f, p * std::pow(a.v, p - 1.0));
}
template <int N> inline Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  Dual<N> r{typename Dual<N>::NoInit()}; r.v = std::atan2(y.v, x.v);
  const double den = 1.0 / (x.v * x.v + y.v * y.v);
  for (int k = 0; k < N; ++k) r.d[k] = (x.v * y.d[k] - y.v * x.d[k]) * den;
  return r;
}
template <int N> inline bool isfinite(const Dual<N>& a) { return std::isfinite(a.v); }
template <int N> inline bool isnan(const Dual<N>& a) { return std::isnan(a.v); }

/// The value part of a scalar (identity for double): for branching inside templated code.
inline double value(double x) { return x; }
template <int N> inline double value(const Dual<N>& x) { return x.v; }

}  // namespace dyn
}  // namespace cosmos

namespace Eigen {
template <int N>
struct NumTraits<cosmos::dyn::Dual<N>> : NumTraits<double> {
  typedef cosmos::dyn::Dual<N> Real;
  typedef cosmos::dyn::Dual<N> NonInteger;
  typedef cosmos::dyn::Dual<N> Nested;
  typedef double Literal;
  enum {
    IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
    ReadCost = N + 1, AddCost = N + 1, MulCost = 2 * N + 1
  };
};
// double (*) Dual and Dual (*) double inside Eigen expressions yield Dual.
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<cosmos::dyn::Dual<N>, double, BinOp> { typedef cosmos::dyn::Dual<N> ReturnType; };
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<double, cosmos::dyn::Dual<N>, BinOp> { typedef cosmos::dyn::Dual<N> ReturnType; };
}  // namespace Eigen
