// The same value + Jacobian helper as autodiff.hpp, through Eigen's AutoDiffScalar with a
// fixed-size derivative vector. Measured faster than Dual<N> on the per-node defect (see
// docs/benchmarks.md, "offline_opt dynamics"); the results agree to rounding (tested).
// f must be generic in its scalar (template <class S> void f(const S*, S*)), use
// value(x) rather than x.v, and use ADL math (using std::sin; sin(x)).
#pragma once

#include "cosmos/dyn/dual.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace cosmos {
namespace dyn {

template <int N>
using EigenAd = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

/// The value part of an Eigen AutoDiffScalar (see value() in dual.hpp).
template <class Der>
inline double value(const Eigen::AutoDiffScalar<Der>& x) {
  return x.value();
}

/// y = f(x) (NY values) and J = df/dx (NY x NX row-major, jac[r*NX + c]), one pass of
/// EigenAd<NX>. No heap allocation (fixed-size derivative vectors on the stack).
template <int NX, int NY, class F>
void value_and_jacobian_eigen(F&& f, const double* x, double* y, double* jac) {
  using AD = EigenAd<NX>;
  AD xa[NX];
  AD ya[NY];
  for (int i = 0; i < NX; ++i) xa[i] = AD(x[i], NX, i);
  f(static_cast<const AD*>(xa), static_cast<AD*>(ya));
  for (int r = 0; r < NY; ++r) {
    y[r] = ya[r].value();
    // An output set from a constant has the zero derivative its constructor gave it.
    for (int c = 0; c < NX; ++c) jac[r * NX + c] = ya[r].derivatives()[c];
  }
}

}  // namespace dyn
}  // namespace cosmos
