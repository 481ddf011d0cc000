// Second derivatives of a node's energy e(q, qd) = ½ q̇ᵀ D(q) q̇ + V(q) over (q, qd), packed
// lower (32 inputs), without a Dual2 pass over the velocities: d²e/dq̇² = D(q) and
// d²e/dq̇ dq = d(D(q) q̇)/dq (first-order duals over q); only d²e/dq² needs second order,
// and there one Dual2<8> pass per leg is exact (terms.hpp: per_leg). Shared by the energy
// objective (V = the CoG height term) and the stability criterion (V = 0), which had
// Dual2<19> passes over (q, qd): the objective's Hessian 33.2 -> 9.8 ms with it
// (bench_hessian), the criterion's in docs/benchmarks.md ("lgl-q's Hessian").
// Internal to offline_opt/formulation.
#pragma once

#include <cosmos/dyn/autodiff.hpp>

#include <algorithm>

#include "blocks.hpp"
#include "terms.hpp"

namespace cosmos::opt::terms {

// f: the energy as a generic callable of (q, qd) (32 inputs, one output); it must be
// ½ q̇ᵀ D(q) q̇ plus a function of q alone (checked by the Hessian tests).
template <class F>
struct StateEnergyHessian {
  F f;
  const dyn::RobotModel* m;
  HessianPlan<8> plan = HessianPlan<8>(per_leg(0));
  static constexpr int kH = 2 * kN * (2 * kN + 1) / 2;
  static constexpr int at(int i, int j) { return i * (i + 1) / 2 + j; }  // i >= j
  void operator()(const double* in, double* he) const {
    std::fill_n(he, kH, 0.0);
    double v[2 * 36];  // two passes of 8 inputs: at most 2 x 36 pairs
    const double one = 1.0;
    plan.template values<2 * kN, 1>(f, in, &one, v);
    for (size_t e = 0; e < plan.pairs().size(); ++e)
      he[at(plan.pairs()[e].first, plan.pairs()[e].second)] = v[e];
    using D = dyn::Dual<kN>;
    dyn::VecN<D> q;
    for (int i = 0; i < kN; ++i) q(i) = D::variable(in[i], i);
    dyn::MatN<D> M;
    dyn::mass_matrix(*m, q, M);
    const double* qd = in + kN;
    for (int r = 0; r < kN; ++r) {
      for (int j = 0; j < kN; ++j) {
        double s = 0;
        for (int c = 0; c < kN; ++c) s += M(r, c).d[j] * qd[c];
        he[at(kN + r, j)] = s;
      }
      for (int c = 0; c <= r; ++c) he[at(kN + r, kN + c)] = M(r, c).v;
    }
  }
};

}  // namespace cosmos::opt::terms
