// Second-order forward-mode numbers ("hyper-duals" with a packed Hessian), for exact
// Hessians of the per-node NLP blocks: x = v + g.dx + 1/2 dx^T H dx, truncated after
// second order. H is symmetric, so only its lower triangle is carried, packed row by row
// (entry (i, j), i >= j, at i (i + 1) / 2 + j): N (N + 1) / 2 numbers instead of the
// N^2 of nesting two first-order duals. Plain old data (no heap); works in the templated
// dynamics exactly like Dual<N> (cosmos/dyn/dual.hpp). Cost of one product: ~2 N^2 flops.
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "cosmos/dyn/dual.hpp"  // value(double), so templated code finds one overload set

namespace cosmos {
namespace dyn {

template <int N>
struct Dual2 {
  static_assert(N >= 1, "Dual2 needs at least one direction");
  static constexpr int kH = N * (N + 1) / 2;
  double v;      // value
  double g[N];   // gradient
  double h[kH];  // Hessian, lower triangle packed by rows

  struct NoInit {};
  Dual2() : v(0) { zero(); }
  explicit Dual2(NoInit) {}
  Dual2(double x) : v(x) { zero(); }  // NOLINT: implicit, so constants mix freely
  /// A variable: value x, gradient e_k (0 <= k < N), zero Hessian.
  static Dual2 variable(double x, int k) { Dual2 r(x); r.g[k] = 1.0; return r; }
  /// Index of Hessian entry (i, j), i >= j.
  static constexpr int idx(int i, int j) { return i * (i + 1) / 2 + j; }

  void zero() {
    for (int k = 0; k < N; ++k) g[k] = 0.0;
    for (int k = 0; k < kH; ++k) h[k] = 0.0;
  }
  Dual2& operator+=(const Dual2& b) {
    v += b.v;
    for (int k = 0; k < N; ++k) g[k] += b.g[k];
    for (int k = 0; k < kH; ++k) h[k] += b.h[k];
    return *this;
  }
  Dual2& operator-=(const Dual2& b) {
    v -= b.v;
    for (int k = 0; k < N; ++k) g[k] -= b.g[k];
    for (int k = 0; k < kH; ++k) h[k] -= b.h[k];
    return *this;
  }
  Dual2& operator*=(const Dual2& b);
  Dual2& operator/=(const Dual2& b);
  Dual2& operator+=(double b) { v += b; return *this; }
  Dual2& operator-=(double b) { v -= b; return *this; }
  Dual2& operator*=(double b) {
    v *= b;
    for (int k = 0; k < N; ++k) g[k] *= b;
    for (int k = 0; k < kH; ++k) h[k] *= b;
    return *this;
  }
  Dual2& operator/=(double b) { return *this *= (1.0 / b); }
};

namespace detail {
// r = a b (r may not alias a or b).
template <int N>
inline void mul2(const Dual2<N>& a, const Dual2<N>& b, Dual2<N>& r) {
  r.v = a.v * b.v;
  for (int k = 0; k < N; ++k) r.g[k] = a.g[k] * b.v + a.v * b.g[k];
  int t = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j, ++t)
      r.h[t] = a.h[t] * b.v + a.v * b.h[t] + a.g[i] * b.g[j] + a.g[j] * b.g[i];
}
// r += a b.
template <int N>
inline void fma2(const Dual2<N>& a, const Dual2<N>& b, Dual2<N>& r) {
  r.v += a.v * b.v;
  for (int k = 0; k < N; ++k) r.g[k] += a.g[k] * b.v + a.v * b.g[k];
  int t = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j, ++t)
      r.h[t] += a.h[t] * b.v + a.v * b.h[t] + a.g[i] * b.g[j] + a.g[j] * b.g[i];
}
// f(a) with f(a.v) = f0, f' = f1, f'' = f2.
template <int N>
inline Dual2<N> chain2(const Dual2<N>& a, double f0, double f1, double f2) {
  Dual2<N> r{typename Dual2<N>::NoInit()};
  r.v = f0;
  for (int k = 0; k < N; ++k) r.g[k] = f1 * a.g[k];
  int t = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j <= i; ++j, ++t) r.h[t] = f1 * a.h[t] + f2 * a.g[i] * a.g[j];
  return r;
}
}  // namespace detail

template <int N>
inline Dual2<N> operator+(const Dual2<N>& a) { return a; }
template <int N>
inline Dual2<N> operator-(const Dual2<N>& a) { Dual2<N> r = a; r *= -1.0; return r; }
template <int N>
inline Dual2<N> operator+(Dual2<N> a, const Dual2<N>& b) { return a += b; }
template <int N>
inline Dual2<N> operator-(Dual2<N> a, const Dual2<N>& b) { return a -= b; }
template <int N>
inline Dual2<N> operator*(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r{typename Dual2<N>::NoInit()};
  detail::mul2(a, b, r);
  return r;
}
template <int N>
inline Dual2<N> inverse(const Dual2<N>& b) {
  const double i = 1.0 / b.v;
  return detail::chain2(b, i, -i * i, 2.0 * i * i * i);
}
template <int N>
inline Dual2<N> operator/(const Dual2<N>& a, const Dual2<N>& b) { return a * inverse(b); }
template <int N>
inline Dual2<N>& Dual2<N>::operator*=(const Dual2<N>& b) { return *this = *this * b; }
template <int N>
inline Dual2<N>& Dual2<N>::operator/=(const Dual2<N>& b) { return *this = *this / b; }

template <int N> inline Dual2<N> operator+(Dual2<N> a, double b) { return a += b; }
template <int N> inline Dual2<N> operator+(double a, Dual2<N> b) { return b += a; }
template <int N> inline Dual2<N> operator-(Dual2<N> a, double b) { return a -= b; }
template <int N> inline Dual2<N> operator-(double a, const Dual2<N>& b) { Dual2<N> r = -b; return r += a; }
template <int N> inline Dual2<N> operator*(Dual2<N> a, double b) { return a *= b; }
template <int N> inline Dual2<N> operator*(double a, Dual2<N> b) { return b *= a; }
template <int N> inline Dual2<N> operator/(Dual2<N> a, double b) { return a *= (1.0 / b); }
template <int N> inline Dual2<N> operator/(double a, const Dual2<N>& b) { return inverse(b) *= a; }

#define COSMOS_DUAL2_CMP(op)                                                                        \
  template <int N> inline bool operator op(const Dual2<N>& a, const Dual2<N>& b) { return a.v op b.v; } \
  template <int N> inline bool operator op(const Dual2<N>& a, double b) { return a.v op b; }           \
  template <int N> inline bool operator op(double a, const Dual2<N>& b) { return a op b.v; }
COSMOS_DUAL2_CMP(<)
COSMOS_DUAL2_CMP(<=)
COSMOS_DUAL2_CMP(>)
COSMOS_DUAL2_CMP(>=)
COSMOS_DUAL2_CMP(==)
COSMOS_DUAL2_CMP(!=)
#undef COSMOS_DUAL2_CMP

template <int N> inline Dual2<N> sin(const Dual2<N>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return detail::chain2(a, s, c, -s);
}
template <int N> inline Dual2<N> cos(const Dual2<N>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return detail::chain2(a, c, -s, -c);
}
template <int N> inline Dual2<N> exp(const Dual2<N>& a) {
  const double e = std::exp(a.v);
  return detail::chain2(a, e, e, e);
}
template <int N> inline Dual2<N> log(const Dual2<N>& a) {
  const double i = 1.0 / a.v;
  return detail::chain2(a, std::log(a.v), i, -i * i);
}
/// sqrt: derivatives at 0 are infinite, as in exact arithmetic.
template <int N> inline Dual2<N> sqrt(const Dual2<N>& a) {
  const double s = std::sqrt(a.v);
  return detail::chain2(a, s, 0.5 / s, -0.25 / (s * a.v));
}
template <int N> inline Dual2<N> pow(const Dual2<N>& a, double p) {
  return detail::chain2(a, std::pow(a.v, p), p * std::pow(a.v, p - 1.0),
                        p * (p - 1.0) * std::pow(a.v, p - 2.0));
}
template <int N> inline Dual2<N> abs(const Dual2<N>& a) { return a.v < 0 ? -a : a; }
template <int N> inline Dual2<N> fabs(const Dual2<N>& a) { return abs(a); }
template <int N> inline bool isfinite(const Dual2<N>& a) { return std::isfinite(a.v); }
template <int N> inline bool isnan(const Dual2<N>& a) { return std::isnan(a.v); }
template <int N> inline double value(const Dual2<N>& x) { return x.v; }

// Fused kernels of cosmos/dyn/detail/small_ops.hpp (found by overload resolution there):
// one pass per sum of products instead of a temporary per product.
namespace detail {
template <int N>
inline Dual2<N> dot3(const Dual2<N>& a0, const Dual2<N>& a1, const Dual2<N>& a2,
                     const Dual2<N>& b0, const Dual2<N>& b1, const Dual2<N>& b2) {
  Dual2<N> r{typename Dual2<N>::NoInit()};
  mul2(a0, b0, r);
  fma2(a1, b1, r);
  fma2(a2, b2, r);
  return r;
}
template <int N>
inline Dual2<N> diffprod(const Dual2<N>& a, const Dual2<N>& b, const Dual2<N>& c,
                         const Dual2<N>& d) {
  Dual2<N> r{typename Dual2<N>::NoInit()}, cd{typename Dual2<N>::NoInit()};
  mul2(a, b, r);
  mul2(c, d, cd);
  return r -= cd;
}
}  // namespace detail

}  // namespace dyn
}  // namespace cosmos

namespace Eigen {
template <int N>
struct NumTraits<cosmos::dyn::Dual2<N>> : NumTraits<double> {
  typedef cosmos::dyn::Dual2<N> Real;
  typedef cosmos::dyn::Dual2<N> NonInteger;
  typedef cosmos::dyn::Dual2<N> Nested;
  typedef double Literal;
  enum {
    IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1,
    ReadCost = N * (N + 3) / 2 + 1, AddCost = N * (N + 3) / 2 + 1, MulCost = N * N + 3 * N + 1
  };
};
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<cosmos::dyn::Dual2<N>, double, BinOp> { typedef cosmos::dyn::Dual2<N> ReturnType; };
template <int N, typename BinOp>
struct ScalarBinaryOpTraits<double, cosmos::dyn::Dual2<N>, BinOp> { typedef cosmos::dyn::Dual2<N> ReturnType; };
}  // namespace Eigen
