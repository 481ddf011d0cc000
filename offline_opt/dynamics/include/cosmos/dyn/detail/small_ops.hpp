// 3-vector kernels used by the dynamics: dot, cross, 3x3 products. The generic versions
// are plain Eigen-style arithmetic (double, AutoDiffScalar); the Dual<N> overloads fuse a
// whole sum of products into one pass over the N derivatives instead of one temporary
// per product, which is where forward-mode time goes.
#pragma once

#include "cosmos/dyn/dual.hpp"
#include "cosmos/dyn/dual2.hpp"  // its fused kernels must be declared before the templates below

#include <Eigen/Core>

namespace cosmos {
namespace dyn {
namespace detail {

// a0 b0 + a1 b1 + a2 b2 -----------------------------------------------------------------
template <class S>
inline S dot3(const S& a0, const S& a1, const S& a2, const S& b0, const S& b1, const S& b2) {
  return a0 * b0 + a1 * b1 + a2 * b2;
}
template <int N>
inline Dual<N> dot3(const Dual<N>& a0, const Dual<N>& a1, const Dual<N>& a2, const Dual<N>& b0,
                    const Dual<N>& b1, const Dual<N>& b2) {
  Dual<N> r{typename Dual<N>::NoInit()};
  for (int k = 0; k < N; ++k)
    r.d[k] = a0.d[k] * b0.v + a0.v * b0.d[k] + a1.d[k] * b1.v + a1.v * b1.d[k] + a2.d[k] * b2.v +
             a2.v * b2.d[k];
  r.v = a0.v * b0.v + a1.v * b1.v + a2.v * b2.v;
  return r;
}
// a0 c0 + a1 c1 + a2 c2 with constant c ---------------------------------------------------
template <class S>
inline S dot3c(const S& a0, const S& a1, const S& a2, double c0, double c1, double c2) {
  return a0 * c0 + a1 * c1 + a2 * c2;
}
template <int N>
inline Dual<N> dot3c(const Dual<N>& a0, const Dual<N>& a1, const Dual<N>& a2, double c0, double c1,
                     double c2) {
  Dual<N> r{typename Dual<N>::NoInit()};
  for (int k = 0; k < N; ++k) r.d[k] = a0.d[k] * c0 + a1.d[k] * c1 + a2.d[k] * c2;
  r.v = a0.v * c0 + a1.v * c1 + a2.v * c2;
  return r;
}
// a b - c d --------------------------------------------------------------------------------
template <class S>
inline S diffprod(const S& a, const S& b, const S& c, const S& d) {
  return a * b - c * d;
}
template <int N>
inline Dual<N> diffprod(const Dual<N>& a, const Dual<N>& b, const Dual<N>& c, const Dual<N>& d) {
  Dual<N> r{typename Dual<N>::NoInit()};
  for (int k = 0; k < N; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k] - c.d[k] * d.v - c.v * d.d[k];
  r.v = a.v * b.v - c.v * d.v;
  return r;
}

// Vector forms --------------------------------------------------------------------------------
template <class S>
inline Eigen::Matrix<S, 3, 1> cross(const Eigen::Matrix<S, 3, 1>& a, const Eigen::Matrix<S, 3, 1>& b) {
  return Eigen::Matrix<S, 3, 1>(diffprod(a[1], b[2], a[2], b[1]), diffprod(a[2], b[0], a[0], b[2]),
                                diffprod(a[0], b[1], a[1], b[0]));
}
template <class S>
inline S dot(const Eigen::Matrix<S, 3, 1>& a, const Eigen::Matrix<S, 3, 1>& b) {
  return dot3(a[0], a[1], a[2], b[0], b[1], b[2]);
}
/// A v.
template <class S>
inline Eigen::Matrix<S, 3, 1> mul(const Eigen::Matrix<S, 3, 3>& A, const Eigen::Matrix<S, 3, 1>& v) {
  Eigen::Matrix<S, 3, 1> r;
  for (int i = 0; i < 3; ++i) r[i] = dot3(A(i, 0), A(i, 1), A(i, 2), v[0], v[1], v[2]);
  return r;
}
/// A^T v.
template <class S>
inline Eigen::Matrix<S, 3, 1> mulT(const Eigen::Matrix<S, 3, 3>& A, const Eigen::Matrix<S, 3, 1>& v) {
  Eigen::Matrix<S, 3, 1> r;
  for (int i = 0; i < 3; ++i) r[i] = dot3(A(0, i), A(1, i), A(2, i), v[0], v[1], v[2]);
  return r;
}
/// A c with a constant vector c.
template <class S>
inline Eigen::Matrix<S, 3, 1> mulc(const Eigen::Matrix<S, 3, 3>& A, const Eigen::Vector3d& c) {
  Eigen::Matrix<S, 3, 1> r;
  for (int i = 0; i < 3; ++i) r[i] = dot3c(A(i, 0), A(i, 1), A(i, 2), c[0], c[1], c[2]);
  return r;
}
/// C v with a constant matrix C.
template <class S>
inline Eigen::Matrix<S, 3, 1> cmul(const Eigen::Matrix3d& C, const Eigen::Matrix<S, 3, 1>& v) {
  Eigen::Matrix<S, 3, 1> r;
  for (int i = 0; i < 3; ++i) r[i] = dot3c(v[0], v[1], v[2], C(i, 0), C(i, 1), C(i, 2));
  return r;
}
/// A C with a constant matrix C.
template <class S>
inline Eigen::Matrix<S, 3, 3> mulc(const Eigen::Matrix<S, 3, 3>& A, const Eigen::Matrix3d& C) {
  Eigen::Matrix<S, 3, 3> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = dot3c(A(i, 0), A(i, 1), A(i, 2), C(0, j), C(1, j), C(2, j));
  return r;
}
/// A B.
template <class S>
inline Eigen::Matrix<S, 3, 3> mul(const Eigen::Matrix<S, 3, 3>& A, const Eigen::Matrix<S, 3, 3>& B) {
  Eigen::Matrix<S, 3, 3> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = dot3(A(i, 0), A(i, 1), A(i, 2), B(0, j), B(1, j), B(2, j));
  return r;
}
/// A B^T.
template <class S>
inline Eigen::Matrix<S, 3, 3> mulBT(const Eigen::Matrix<S, 3, 3>& A, const Eigen::Matrix<S, 3, 3>& B) {
  Eigen::Matrix<S, 3, 3> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = dot3(A(i, 0), A(i, 1), A(i, 2), B(j, 0), B(j, 1), B(j, 2));
  return r;
}

// double: Eigen's own (vectorised) products. Non-templates win overload resolution.
inline Eigen::Vector3d cross(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.cross(b); }
inline double dot(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.dot(b); }
inline Eigen::Vector3d mul(const Eigen::Matrix3d& A, const Eigen::Vector3d& v) { return A * v; }
inline Eigen::Vector3d mulT(const Eigen::Matrix3d& A, const Eigen::Vector3d& v) { return A.transpose() * v; }
inline Eigen::Vector3d mulc(const Eigen::Matrix3d& A, const Eigen::Vector3d& c) { return A * c; }
inline Eigen::Vector3d cmul(const Eigen::Matrix3d& C, const Eigen::Vector3d& v) { return C * v; }
inline Eigen::Matrix3d mulc(const Eigen::Matrix3d& A, const Eigen::Matrix3d& C) { return A * C; }
inline Eigen::Matrix3d mul(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return A * B; }
inline Eigen::Matrix3d mulBT(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return A * B.transpose(); }

}  // namespace detail
}  // namespace dyn
}  // namespace cosmos
