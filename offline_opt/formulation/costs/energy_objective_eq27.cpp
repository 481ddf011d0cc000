// Eq. (27), the objective (eq. 20 on the collocation nodes): the squared change of the total
// energy E(t) - E(0), summed with the quadrature weights (cost "energy_change", weight
// `energy_weight`, 0.01), with E(0) the variable "energy_ref" held equal to the first node's energy (set
// "energy_reference").
#include "gait_problem.hpp"

#include <algorithm>

#include "blocks.hpp"
#include "costs/node_quadrature_cost.hpp"
#include "costs/per_time_cost.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// Total energy for the objective: KE + m |g| (height of the CoG above the slope plane).
auto energy_fn(const dyn::RobotModel* m, Ground g) {
  const double mg = m->total_mass * m->gravity.norm();
  return [m, g, mg](const auto* x, auto* y) {
    const auto q = load16(x);
    const auto qd = load16(x + kN);
    y[0] = dyn::kinetic_energy(*m, q, qd) + mg * dot3(g.n, dyn::com_position(*m, q));
  };
}

// The total energy KE + V(q) (energy_fn) without a Dual2<32> pass: KE = ½ q̇ᵀ D(q) q̇, so
// d²/dq̇² = D(q) and d²/dq̇ dq = d(D(q) q̇)/dq (first-order duals over q); only d²/dq²
// needs second order, and there the per-leg passes apply (V is affine in the base
// position too). The whole objective Hessian: 33.2 -> 9.8 ms with it (bench_hessian).
template <class F>
struct EnergyNodeHessian {
  F f;
  const dyn::RobotModel* m;
  HessianPlan<8> plan = HessianPlan<8>(per_leg(0));
  void operator()(const double* in, double* he) const {
    constexpr int kH = 2 * kN * (2 * kN + 1) / 2;
    auto at = [](int i, int j) { return i * (i + 1) / 2 + j; };  // i >= j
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

}  // namespace

double GaitProblem::energy(const V16& q, const V16& qd) const {
  double in[2 * kN], e;
  for (int i = 0; i < kN; ++i) in[i] = q(i), in[kN + i] = qd(i);
  energy_fn(&m_, ground_of(g_.slope_deg))(static_cast<const double*>(in), &e);
  return e;
}

void GaitProblem::add_energy_objective() {
  const Ground g = ground_of(g_.slope_deg);
  // The reference energy E (last variable) and E = e(first node): see NodeQuadratureCost.
  energy_ref_ = p_.add_variables("energy_ref", Eigen::VectorXd::Constant(1, -kInf),
                                 Eigen::VectorXd::Constant(1, kInf), Eigen::VectorXd::Zero(1),
                                 Eigen::VectorXd::Constant(1, 100.0));
  auto ref_fn = [e = energy_fn(&m_, g)](const auto* x, auto* y) {
    e(x, y);
    y[0] -= x[2 * kN];
  };
  auto ref = make_block_set<2 * kN + 1, 1, 19, 2 * kN>(names::kEnergyRef, ref_fn);
  ref->set_passes({state_pass<19>(0, true, 0), state_pass<19>(0, false, 0)});
  ref->add_eq(cols_of<2 * kN + 1>({{st_[0].q, kN}, {st_[0].qd, kN}, {energy_ref_, 1}}), ref_fn, 1.0);
  p_.add_constraint(std::move(ref));
  using E = decltype(energy_fn(&m_, g));
  std::unique_ptr<CostTerm> c = std::make_unique<NodeQuadratureCost<E, EnergyNodeHessian<E>>>(
      "energy_change", energy_fn(&m_, g), EnergyNodeHessian<E>{energy_fn(&m_, g), &m_}, this,
      g_.f.energy_weight, energy_ref_, 0.0);
  // energy_per_time: the integral's time average (README "The step time").
  if (g_.f.energy_per_time) c = std::make_unique<PerTimeCost>(std::move(c), this);
  p_.add_cost(std::move(c));
}

}  // namespace cosmos::opt
