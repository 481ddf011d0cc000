// Eqs. (A1)-(A2), the impact map at the end of every step: momentum jump
// D(q)(q̇+ - q̇-) = J_impᵀ δF and J_imp q̇+ = 0 with the landing sole (set "impact_map");
// q̇+ is the next step's q̇ at node 0.
#include "gait_problem.hpp"

#include <algorithm>

#include "blocks.hpp"
#include "mass_contact_derivatives.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// Impact map (A1)-(A2): D(q)(qd+ - qd-) - J^T dF (16); J qd+ (6).
// In: q, qd-, qd+, dF (54). J: the landing sole.
auto impact_fn(const dyn::RobotModel* m, dyn::SiteId land) {
  return [m, land](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qm = load16(x + kN), qp = load16(x + 2 * kN);
    const S* f = x + 3 * kN;
    dyn::MatN<S> M;
    dyn::mass_matrix(*m, q, M);
    dyn::Mat6N<S> J;
    dyn::site_jacobian6(*m, q, land, J);
    const dyn::VecN<S> dv = qp - qm;
    for (int i = 0; i < kN; ++i) {
      S r = S(0.0);
      for (int j = 0; j < kN; ++j) r += M(i, j) * dv(j);
      for (int c = 0; c < 6; ++c) r -= J(c, i) * f[c];
      y[i] = r;
    }
    for (int c = 0; c < 6; ++c) {
      S r = S(0.0);
      for (int j = 0; j < kN; ++j) r += J(c, j) * qp(j);
      y[kN + c] = r;
    }
  };
}

// BlockSet's Hessian with the tail (q̇-, q̇+, δF: f is affine in them) crossed with q from
// one Dual<16> evaluation of D(q) and J(q) instead of BlockSet::tail_cross's 39 Dual<16>
// passes of the whole map: with weights w (the 16 momentum rows) and w' (the 6 J q̇+
// rows), d²L/dq̇-_j dq = -sum_i w_i dD_ij/dq, d²L/dq̇+_j dq = sum_i w_i dD_ij/dq +
// sum_c w'_c dJ_cj/dq, d²L/dδF_c dq = -sum_i w_i dJ_ci/dq. Same pattern and order.
template <class F>
class ImpactSet : public BlockSet<54, 22, F, 8, 16> {
 public:
  ImpactSet(std::string name, const dyn::RobotModel* m, dyn::SiteId land)
      : BlockSet<54, 22, F, 8, 16>(std::move(name)), m_(m), land_(land) {}
  void hessian(const double* x, const double* lambda, double* vals) const override {
    double in[54];
    const int per_block = static_cast<int>(this->plan_.pairs().size()) + 38 * kN;
    for (const auto& b : this->blocks_) {
      if (std::all_of(lambda, lambda + 22, [](double v) { return v == 0; })) {
        vals = std::fill_n(vals, per_block, 0.0);  // no weight: skip
        lambda += 22;
        continue;
      }
      for (int i = 0; i < 54; ++i) in[i] = x[b.cols[i]];
      vals = this->plan_.template values<54, 22>(b.f, in, lambda, vals);
      double wD[kN * kN], wJ[6 * kN], wcJ[kN * kN];
      mass_contact_derivatives(*m_, in, land_, lambda, lambda + kN, wD, wJ, wcJ);
      for (int e = 0; e < kN * kN; ++e) *vals++ = -wD[e];  // q̇-
      for (int e = 0; e < kN * kN; ++e) *vals++ = wD[e] + wcJ[e];  // q̇+
      for (int e = 0; e < 6 * kN; ++e) *vals++ = -wJ[e];  // δF
      lambda += 22;
    }
  }

 private:
  const dyn::RobotModel* m_;
  dyn::SiteId land_;
};

}  // namespace

void GaitProblem::add_impact_map(int s) {
  const StepIndex& si = st_[s];
  const std::string p = "/step" + std::to_string(s);
  const dyn::SiteId land = sole(!si.left_stance);
  const int qe = si.q + kN * (N_ - 1), qde = si.qd + kN * (N_ - 1);
  using ImpF = decltype(impact_fn(&m_, land));
  auto imp = std::make_unique<ImpactSet<ImpF>>(names::kImpact + p, &m_, land);
  imp->set_passes(per_leg(0));
  imp->add_eq(cols_of<54>({{qe, kN}, {qde, kN}, {si.qd_plus, kN}, {si.imp, 6}}),
              impact_fn(&m_, land), 1.0);
  p_.add_constraint(std::move(imp));
}

}  // namespace cosmos::opt
