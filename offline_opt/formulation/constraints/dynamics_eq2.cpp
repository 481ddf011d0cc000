// Eq. (2), the continuous dynamics D(q) q̈ + C + G = B u + Jᵀ λ, at every node of every
// step (set "dynamics"): the stance wrench λ acts at the stance sole.
#include "gait_problem.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "blocks.hpp"
#include "mass_contact_derivatives.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// eq. (2) at one node: ID(q, qd, qdd) - B u - J^T lam. In: q, qd, qdd, u, lam (64).
auto dynamics_fn(const dyn::RobotModel* m, dyn::SiteId st) {
  return [m, st](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qd = load16(x + kN), qdd = load16(x + 2 * kN);
    dyn::VecN<S> tau;
    dyn::inverse_dynamics(*m, q, qd, qdd, tau);
    dyn::Mat6N<S> J;
    dyn::site_jacobian6(*m, q, st, J);
    const S* u = x + 3 * kN;
    const S* lam = u + kU;
    for (int i = 0; i < kN; ++i) {
      S r = tau(i);
      for (int c = 0; c < 6; ++c) r -= J(c, i) * lam[c];
      if (i >= dyn::kLegOffset) r -= m->gear[i] * u[i - dyn::kLegOffset];
      y[i] = r;
    }
  };
}

// The parts of eq. (2) at one node with second derivatives, for the Hessian passes (same
// inputs as dynamics_fn; B u is linear): lam . ID(q, qd, qdd) over (q, qd) as a sum of
// one part per leg (DynamicsSet::leg_power), and the contact term -J(q)^T lam over q. J of
// the stance sole reads only the torso's orientation and the stance leg's joints, so its
// second derivatives take one Dual2<8> pass over those (orient_and_leg).
auto contact_fn(const dyn::RobotModel* m, dyn::SiteId st) {
  return [m, st](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    dyn::Mat6N<S> J;
    dyn::site_jacobian6(*m, load16(x), st, J);
    const S* lam = x + 3 * kN + kU;
    for (int i = 0; i < kN; ++i) {
      S r = S(0.0);
      for (int c = 0; c < 6; ++c) r -= J(c, i) * lam[c];
      y[i] = r;
    }
  };
}

// The dynamics blocks with a cheaper exact Jacobian: eq. (2) is linear in qdd, u and
// lam (columns: D(q), -B, -J^T), so dual numbers are needed only along q and qd.
// (Also affine in the tail [32, 64) for the generic Hessian; the override is faster.)
template <class F>
class DynamicsSet : public BlockSet<64, 16, F, 32, 32> {
 public:
  DynamicsSet(std::string name, const dyn::RobotModel* m, dyn::SiteId st)
      : BlockSet<64, 16, F, 32, 32>(std::move(name)), m_(m), st_(st),
        plan_({state_pass<16>(0, true, 3), state_pass<16>(0, false, 3)}),
        leg_plan_{HessianPlan<16>({state_pass<16>(0, true, 3)}), HessianPlan<16>({state_pass<16>(0, false, 3)})},
        jplan_({orient_and_leg(0, st == dyn::kLSole)}) {
    slots(jplan_, &jslot_);
    for (int l = 0; l < 2; ++l) slots(leg_plan_[l], &leg_slot_[l]);
  }
  void jacobian(const double* x, double* vals) const override {
    double in[64], out[16], Jqv[16 * 32];
    for (const auto& b : this->blocks_) {
      for (int i = 0; i < 64; ++i) in[i] = x[b.cols[i]];
      const auto partial = over_q_qd(b, in);
      dyn::value_and_jacobian<32, 16>(partial, in, out, Jqv);
      const dyn::VecN<double> q = load16(static_cast<const double*>(in));
      dyn::MatN<double> M;
      dyn::mass_matrix(*m_, q, M);
      dyn::Mat6N<double> J;
      dyn::site_jacobian6(*m_, q, st_, J);
      for (int r = 0; r < 16; ++r) {
        double* row = vals + 64 * r;
        for (int c = 0; c < 32; ++c) row[c] = Jqv[32 * r + c];
        for (int c = 0; c < 16; ++c) row[32 + c] = M(r, c);
        for (int j = 0; j < kU; ++j)
          row[48 + j] = (r == dyn::kLegOffset + j) ? -m_->gear[r] : 0.0;
        for (int c = 0; c < 6; ++c) row[58 + c] = -J(c, r);
      }
      vals += 64 * 16;
    }
  }
  // Second derivatives over (q, qd): of λ_dyn . ID one Dual2<16> pass per leg (state_pass)
  // over that leg's part alone (dyn::inverse_dynamics_power; the torso's part rides in the
  // left pass), the two added where they share the torso's entries: the base position
  // and, by Galilean invariance, the base's linear velocity do not enter eq. (2) at all,
  // and the legs meet only through the torso, so a pass need not carry the other leg's
  // derivatives through the whole ID. Of -J^T λ one Dual2<8> pass (contact_fn), added
  // into the same entries. q̈ and λ meet q only
  // through D(q) q̈ and J(q)^T λ: mixed terms d/dq (D λ_dyn) and d/dq (J λ_dyn); u is
  // linear.
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (const auto& b : this->blocks_) {
      for (const auto& [i, j] : plan_.pairs()) nz->push_back({b.cols[i], b.cols[j]});
      for (int c : kMixedCols())
        for (int i = 0; i < kN; ++i) nz->push_back({b.cols[c], b.cols[i]});
    }
    return true;
  }
  void hessian(const double* x, const double* lambda, double* vals) const override {
    double in[64];
    const int per_block = static_cast<int>(plan_.pairs().size()) + 22 * kN;
    for (const auto& b : this->blocks_) {
      if (std::all_of(lambda, lambda + 16, [](double v) { return v == 0; })) {
        vals = std::fill_n(vals, per_block, 0.0);  // no weight: skip
        lambda += 16;
        continue;
      }
      for (int i = 0; i < 64; ++i) in[i] = x[b.cols[i]];
      double* pairs = vals;
      vals = std::fill_n(vals, plan_.pairs().size(), 0.0);
      dyn::VecN<double> lam;
      for (int i = 0; i < kN; ++i) lam(i) = lambda[i];
      const double one = 1.0;
      for (int l = 0; l < 2; ++l) {  // left: torso and left leg; right: the right leg
        double hv[16 * 17 / 2];
        const unsigned links = leg_links(l == 0) | (l == 0 ? torso_links() : 0u);
        auto part = [&](const auto* xs, auto* y) {
          y[0] = dyn::inverse_dynamics_power(*m_, load16(xs), load16(xs + kN), load16(xs + 2 * kN), lam, links);
        };
        leg_plan_[l].template values<64, 1>(part, in, &one, hv);
        for (size_t e = 0; e < leg_slot_[l].size(); ++e) pairs[leg_slot_[l][e]] += hv[e];
      }
      double jv[36];  // one pass of 8 inputs
      jplan_.template values<64, 16>(contact_, in, lambda, jv);
      for (size_t e = 0; e < jslot_.size(); ++e) pairs[jslot_[e]] += jv[e];
      double wD[kN * kN], wJ[6 * kN];  // d/dq of lam_dyn . D and lam_dyn . J^T
      mass_contact_derivatives(*m_, in, st_, lambda, nullptr, wD, wJ, nullptr);
      vals = std::copy_n(wD, kN * kN, vals);
      for (int e = 0; e < 6 * kN; ++e) *vals++ = -wJ[e];
      lambda += 16;
    }
  }

 private:
  // The block's function of (q, qd) alone, q̈, u, λ held at in[32..64).
  template <class B>
  static auto over_q_qd(const B& b, const double* in) {
    return [&b, in](const auto* xs, auto* y) {
      using S = std::decay_t<decltype(*xs)>;
      S full[64];
      for (int i = 0; i < 32; ++i) full[i] = xs[i];
      for (int i = 32; i < 64; ++i) full[i] = S(in[i]);
      b.f(static_cast<const S*>(full), y);
    };
  }
  static std::array<int, 22> kMixedCols() {  // q̈ (32..47) then λ (58..63)
    std::array<int, 22> c{};
    for (int i = 0; i < 16; ++i) c[i] = 32 + i;
    for (int i = 0; i < 6; ++i) c[16 + i] = 58 + i;
    return c;
  }
  const dyn::RobotModel* m_;
  dyn::SiteId st_;
  HessianPlan<16> plan_;
  // Each pass's pair -> its index in plan_'s pairs (plan_: the pattern and its order).
  template <int P>
  void slots(const HessianPlan<P>& plan, std::vector<int>* slot) const {
    for (const auto& e : plan.pairs()) {
      const auto it = std::find(plan_.pairs().begin(), plan_.pairs().end(), e);
      if (it == plan_.pairs().end()) throw std::logic_error("dynamics: a pass pair outside the pattern");
      slot->push_back(static_cast<int>(it - plan_.pairs().begin()));
    }
  }
  // The links of one leg, and of the torso (the rest): lam . ID is the sum of the three
  // parts, each reading its links' and their ancestors' coordinates only.
  static unsigned leg_links(bool left) { return 0x1Fu << kLegFirst[left ? 0 : 1]; }
  static unsigned torso_links() { return dyn::kAllLinks & ~(leg_links(true) | leg_links(false)); }
  HessianPlan<16> leg_plan_[2];  // one pass each: the left part, the right part
  std::vector<int> leg_slot_[2];
  HessianPlan<8> jplan_;
  std::vector<int> jslot_;
  decltype(contact_fn(nullptr, dyn::kLSole)) contact_ = contact_fn(m_, st_);
};

}  // namespace

void GaitProblem::add_dynamics(int s) {
  const StepIndex& si = st_[s];
  const std::string p = "/step" + std::to_string(s);
  using DynF = decltype(dynamics_fn(&m_, dyn::kLSole));
  auto dset = std::make_unique<DynamicsSet<DynF>>(names::kDynamics + p, &m_,
                                                  sole(si.left_stance));
  for (int k = 0; k < N_; ++k)
    dset->add_eq(cols_of<64>({{si.q + kN * k, kN}, {si.qd + kN * k, kN},
                              {si.qdd + kN * k, kN}, {si.u + kU * k, kU},
                              {si.lam + 6 * k, 6}}),
                 dynamics_fn(&m_, sole(si.left_stance)), 20.0);
  p_.add_constraint(std::move(dset));
}

}  // namespace cosmos::opt
