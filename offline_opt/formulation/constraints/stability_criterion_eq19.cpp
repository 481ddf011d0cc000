// Eq. (19), the energy-based stability criterion (Lemma 1): the kinetic energy change of
// every step, swing plus impact, KE(end, after impact) - KE(start) <= 0 (set
// "stability_criterion").
#include "gait_problem.hpp"

#include <algorithm>
#include <stdexcept>

#include "blocks.hpp"
#include "state_energy_hessian.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// eq. (19): KE(end, after impact) - KE(start) (J). In: q0, qd0, qN, qd+ (64).
auto criterion_fn(const dyn::RobotModel* m) {
  return [m](const auto* x, auto* y) {
    y[0] = dyn::kinetic_energy(*m, load16(x + 2 * kN), load16(x + 3 * kN)) -
           dyn::kinetic_energy(*m, load16(x), load16(x + kN));
  };
}

auto kinetic_fn(const dyn::RobotModel* m) {
  return [m](const auto* x, auto* y) { y[0] = dyn::kinetic_energy(*m, load16(x), load16(x + kN)); };
}

// The pattern is the four Dual2<19> passes' (per state and leg, state_pass), but the values
// come from each KE's own Hessian (StateEnergyHessian: Dual2<8> over q, D(q) and
// d(D q̇)/dq): the passes evaluated both energies in Dual2<19> though each sees one.
template <class F>
class CriterionSet : public BlockSet<64, 1, F, 19, 64> {
  using Base = BlockSet<64, 1, F, 19, 64>;
  using K = decltype(kinetic_fn(nullptr));

 public:
  CriterionSet(std::string name, const dyn::RobotModel* m) : Base(std::move(name)), ke_{kinetic_fn(m), m} {
    this->set_passes({state_pass<19>(0, true, 0), state_pass<19>(0, false, 0),
                      state_pass<19>(2 * kN, true, 0), state_pass<19>(2 * kN, false, 0)});
    for (const auto& [i, j] : this->plan_.pairs())  // no pass mixes the two states
      if ((i >= 2 * kN) != (j >= 2 * kN)) throw std::logic_error("criterion: a pass mixes both states");
  }
  void hessian(const double* x, const double* lambda, double* vals) const override {
    const auto& pairs = this->plan_.pairs();
    double in[64], h0[StateEnergyHessian<K>::kH], h1[StateEnergyHessian<K>::kH];
    for (const auto& b : this->blocks_) {
      const double w = *lambda++;
      if (w == 0) {  // no weight: skip
        vals = std::fill_n(vals, pairs.size(), 0.0);
        continue;
      }
      for (int i = 0; i < 64; ++i) in[i] = x[b.cols[i]];
      ke_(in, h0);
      ke_(in + 2 * kN, h1);
      for (const auto& [i, j] : pairs)
        *vals++ = i >= 2 * kN ? w * h1[StateEnergyHessian<K>::at(i - 2 * kN, j - 2 * kN)]
                              : -w * h0[StateEnergyHessian<K>::at(i, j)];
    }
  }

 private:
  StateEnergyHessian<K> ke_;
};

}  // namespace

void GaitProblem::add_stability_criterion(int s) {
  const StepIndex& si = st_[s];
  using CrF = decltype(criterion_fn(&m_));
  auto cr = std::make_unique<CriterionSet<CrF>>(names::kCriterion + std::string("/step") + std::to_string(s), &m_);
  cr->add(cols_of<64>({{si.q, kN}, {si.qd, kN}, {si.q + kN * (N_ - 1), kN}, {si.qd_plus, kN}}),
          criterion_fn(&m_), {-kInf}, {0.0}, {1.0});
  p_.add_constraint(std::move(cr));
}

}  // namespace cosmos::opt
