// Value + dense Jacobian of a vector function by forward-mode dual numbers.
//   f is a generic callable: template <class S> void f(const S* x, S* y), written once
//   and instantiated with double and with Dual<C>. x has NX entries, y has NY.
#pragma once

#include "cosmos/dyn/dual.hpp"

namespace cosmos {
namespace dyn {

/// Largest number of directions evaluated in one pass; wider inputs are split into
/// chunks of this many columns (one evaluation of f per chunk).
constexpr int kMaxDualDirections = 64;

/// Evaluates y = f(x) (NY values) and J = df/dx (NY x NX, row-major: jac[r*NX + c]).
/// Chunk = directions per pass (default: all NX at once if NX <= kMaxDualDirections).
/// No heap allocation: the dual copies of x and y live on the stack
/// (about (NX+NY)*(Chunk+1)*8 bytes).
template <int NX, int NY, int Chunk = (NX <= kMaxDualDirections ? NX : 32), class F>
void value_and_jacobian(F&& f, const double* x, double* y, double* jac) {
  static_assert(NX >= 1 && NY >= 1 && Chunk >= 1, "sizes must be positive");
  using D = Dual<Chunk>;
  D xd[NX];
  D yd[NY];
  for (int c0 = 0; c0 < NX; c0 += Chunk) {
    for (int i = 0; i < NX; ++i) {
      xd[i] = D(x[i]);
      if (i >= c0 && i < c0 + Chunk) xd[i].d[i - c0] = 1.0;
    }
    f(static_cast<const D*>(xd), static_cast<D*>(yd));
    const int width = (NX - c0 < Chunk) ? NX - c0 : Chunk;
    for (int r = 0; r < NY; ++r)
      for (int k = 0; k < width; ++k) jac[r * NX + c0 + k] = yd[r].d[k];
  }
  for (int r = 0; r < NY; ++r) y[r] = yd[r].v;
}

/// Eigen convenience: J is NY x NX (any storage order).
template <int NX, int NY, int Chunk = (NX <= kMaxDualDirections ? NX : 32), class F,
          int Opt>
void value_and_jacobian(F&& f, const Eigen::Matrix<double, NX, 1>& x,
                        Eigen::Matrix<double, NY, 1>& y,
                        Eigen::Matrix<double, NY, NX, Opt>& J) {
  Eigen::Matrix<double, NY, NX, Eigen::RowMajor> Jr;
  value_and_jacobian<NX, NY, Chunk>(f, x.data(), y.data(), Jr.data());
  J = Jr;
}

}  // namespace dyn
}  // namespace cosmos
