// Exact second derivatives of a vector function by second-order forward mode (Dual2<N>):
// the Hessian of the weighted sum sum_r w_r f_r(x), which is what an NLP's Lagrangian
// Hessian needs per block. f is the same generic callable as for value_and_jacobian:
//   template <class S> void f(const S* x, S* y),  x: NX entries, y: NY.
#pragma once

#include "cosmos/dyn/dual2.hpp"

namespace cosmos {
namespace dyn {

/// y = f(x) (NY values) and hp = lower triangle of d^2 (w . f) / dx^2, packed by rows
/// (NX (NX + 1) / 2 entries; (i, j), i >= j, at i (i + 1) / 2 + j). One evaluation of f
/// in Dual2<NX>; no heap (about (NX + NY) (NX + 1)(NX + 2) / 2 * 8 bytes of stack, plus
/// f's own temporaries: keep NX <= 32 for the rigid-body functions).
template <int NX, int NY, class F>
void value_and_weighted_hessian(F&& f, const double* x, const double* w, double* y, double* hp) {
  using D = Dual2<NX>;
  D xd[NX];
  D yd[NY];
  for (int i = 0; i < NX; ++i) xd[i] = D::variable(x[i], i);
  f(static_cast<const D*>(xd), static_cast<D*>(yd));
  for (int t = 0; t < D::kH; ++t) {
    double s = 0;
    for (int r = 0; r < NY; ++r) s += w[r] * yd[r].h[t];
    hp[t] = s;
  }
  for (int r = 0; r < NY; ++r) y[r] = yd[r].v;
}

}  // namespace dyn
}  // namespace cosmos
