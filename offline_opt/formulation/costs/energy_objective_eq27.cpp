// Eq. (27), the objective (eq. 20 on the collocation nodes), in one of two readings of
// its ΔE(t), formulation key `energy_form`:
//   "deviation": the change of the total energy since the start, E(t) - E(0) (cost
//     "energy_change"), with E(0) the variable "energy_ref" held equal to the first node's
//     energy (set "energy_reference");
//   "rate": the energy's rate of change dE/dt at each instant (cost "energy_rate"): with
//     the stance sole pinned (no contact work) and no joint damping, the motor power
//     sum_j u_j qd_j (eq. 17's integrand); on a slope plus d/dt of m g (n - up).c, the
//     difference between the objective's energy (CoG height above the slope plane) and
//     the true one, so that both forms measure the same E.
//   "joint_power": ΔE(t) as the vector of the joints' powers (u_j qd_j)_j, whose norm
//     ||ΔE(t)||^2 = sum_j (u_j qd_j)^2 (cost "joint_power"): the rate split by joint, so
//     that one joint's work cannot be cancelled by another's.
// Each is summed with the quadrature weights and weighted by `energy_weight`.
#include "gait_problem.hpp"

#include <algorithm>
#include <cmath>

#include "blocks.hpp"
#include "costs/node_quadrature_cost.hpp"
#include "costs/per_time_cost.hpp"
#include "state_energy_hessian.hpp"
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

// dE/dt of energy_fn's E at a node, W. In: q, qd, u (42). u_j drives coordinate
// kLegOffset + j (B of eq. 2).
auto energy_rate_fn(const dyn::RobotModel* m, Ground g) {
  const Vec3 up = -m->gravity.normalized();
  const Vec3 c = m->total_mass * m->gravity.norm() * (g.n - up);
  const bool slope = c.norm() > 1e-12;
  return [m, c, slope](const auto* x, auto* y) {
    auto p = x[2 * kN] * x[kN + dyn::kLegOffset];
    for (int j = 1; j < kU; ++j) p += x[2 * kN + j] * x[kN + dyn::kLegOffset + j];
    if (slope) p += dot3(c, dyn::com_velocity(*m, load16(x), load16(x + kN)));
    y[0] = p;
  };
}

// Second derivatives of energy_rate_fn, packed lower over (q, qd, u): the power's
// d2/du_j dqd_j = 1 in closed form; on a slope the CoG-velocity term's by one Dual2<19>
// pass per leg (state_pass: ċ is a torso part plus one part per leg, affine in the base
// position and linear in qd).
template <class F>
struct EnergyRateNodeHessian {
  F f;
  bool slope;
  HessianPlan<19> plan = HessianPlan<19>({state_pass<19>(0, true, 0), state_pass<19>(0, false, 0)});
  void operator()(const double* in, double* he) const {
    constexpr int kI = 2 * kN + kU, kH = kI * (kI + 1) / 2;
    auto at = [](int i, int j) { return i * (i + 1) / 2 + j; };  // i >= j
    std::fill_n(he, kH, 0.0);
    for (int j = 0; j < kU; ++j) he[at(2 * kN + j, kN + dyn::kLegOffset + j)] = 1.0;
    if (!slope) return;
    double v[2 * 19 * 20 / 2];  // two passes of 19 inputs: at most 2 x 190 pairs
    const double one = 1.0;
    plan.template values<kI, 1>(f, in, &one, v);
    for (size_t e = 0; e < plan.pairs().size(); ++e)
      he[at(plan.pairs()[e].first, plan.pairs()[e].second)] += v[e];
  }
};

// weight sum_s (t_s/2) sum_k w_k sum_j p_skj^2, p = u_j qd_j (u_j drives coordinate
// kLegOffset + j). Per (s, k, j), with c = weight t_s w_k: d/du = c p qd, d/dqd = c p u,
// d2/du2 = c qd^2, d2/dqd2 = c u^2, d2/du dqd = 2 c p, d2/dt_s du = weight w_k p qd,
// d2/dt_s dqd = weight w_k p u, d/dt_s = weight w_k p^2 / 2.
class JointPowerCost : public CostTerm {
 public:
  JointPowerCost(const GaitProblem* gp, double weight) : CostTerm("joint_power"), gp_(gp), w_(weight) {}
  double value(const double* x) const override {
    double sum = 0;
    each(x, [&](int ts, int, int, double, double, double wk, double p) { sum += 0.5 * x[ts] * wk * p * p; });
    return w_ * sum;
  }
  void add_gradient(const double* x, double* grad) const override {
    each(x, [&](int ts, int cu, int cv, double u, double v, double wk, double p) {
      const double c = w_ * x[ts] * wk;
      grad[cu] += c * p * v;
      grad[cv] += c * p * u;
      grad[ts] += 0.5 * w_ * wk * p * p;
    });
  }
  bool hessian_structure(std::vector<Nz>* nz) const override {
    const double* none = nullptr;
    each(none, [&](int ts, int cu, int cv, double, double, double, double) {
      for (const Nz& e : {Nz{cu, cu}, Nz{cv, cv}, Nz{std::max(cu, cv), std::min(cu, cv)},
                          Nz{std::max(cu, ts), std::min(cu, ts)}, Nz{std::max(cv, ts), std::min(cv, ts)}})
        nz->push_back(e);
    });
    return true;
  }
  void hessian(const double* x, double factor, double* v) const override {
    each(x, [&](int ts, int, int, double u, double qd, double wk, double p) {
      const double c = factor * w_ * x[ts] * wk, ct = factor * w_ * wk * p;
      *v++ = c * qd * qd;
      *v++ = c * u * u;
      *v++ = 2 * c * p;
      *v++ = ct * qd;
      *v++ = ct * u;
    });
  }

 private:
  // f(ts column, u column, qd column, u, qd, w_k, p) for every step, node and joint; with
  // x == nullptr the values are 0 (structure only).
  template <class Fn>
  void each(const double* x, Fn&& f) const {
    for (int s = 0; s < gp_->steps(); ++s) {
      const StepIndex& si = gp_->step(s);
      for (int k = 0; k < gp_->nodes(); ++k)
        for (int j = 0; j < kU; ++j) {
          const int cu = si.u + kU * k + j, cv = si.qd + kN * k + dyn::kLegOffset + j;
          const double u = x ? x[cu] : 0, qd = x ? x[cv] : 0;
          f(si.ts, cu, cv, u, qd, gp_->transcription().w(k), u * qd);
        }
    }
  }
  const GaitProblem* gp_;
  double w_;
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
  std::unique_ptr<CostTerm> c;
  if (g_.f.energy_form == "joint_power") {
    c = std::make_unique<JointPowerCost>(this, g_.f.energy_weight);
  } else if (g_.f.energy_form == "rate") {
    using R = decltype(energy_rate_fn(&m_, g));
    const bool slope = std::abs(g_.slope_deg) > 0;
    c = std::make_unique<NodeQuadratureCost<R, EnergyRateNodeHessian<R>, 2 * kN + kU>>(
        "energy_rate", energy_rate_fn(&m_, g), EnergyRateNodeHessian<R>{energy_rate_fn(&m_, g), slope},
        this, g_.f.energy_weight, -1, 0.0);
  } else {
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
    c = std::make_unique<NodeQuadratureCost<E, StateEnergyHessian<E>>>(
        "energy_change", energy_fn(&m_, g), StateEnergyHessian<E>{energy_fn(&m_, g), &m_}, this,
        g_.f.energy_weight, energy_ref_, 0.0);
  }
  // energy_per_time: the integral's time average (README "The step time").
  if (g_.f.energy_per_time) c = std::make_unique<PerTimeCost>(std::move(c), this);
  p_.add_cost(std::move(c));
}

}  // namespace cosmos::opt
