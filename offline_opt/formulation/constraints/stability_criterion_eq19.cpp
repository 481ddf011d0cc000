// Eq. (19), the energy-based stability criterion (Lemma 1): the kinetic energy change of
// every step, swing plus impact, KE(end, after impact) - KE(start) <= 0 (set
// "stability_criterion").
#include "gait_problem.hpp"

#include "blocks.hpp"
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

}  // namespace

void GaitProblem::add_stability_criterion(int s) {
  const StepIndex& si = st_[s];
  auto cr = make_block_set<64, 1, 19>(names::kCriterion + std::string("/step") + std::to_string(s),
                                  criterion_fn(&m_));
  cr->set_passes({state_pass<19>(0, true, 0), state_pass<19>(0, false, 0),
                  state_pass<19>(2 * kN, true, 0), state_pass<19>(2 * kN, false, 0)});
  cr->add(cols_of<64>({{si.q, kN}, {si.qd, kN}, {si.q + kN * (N_ - 1), kN}, {si.qd_plus, kN}}),
          criterion_fn(&m_), {-kInf}, {0.0}, {1.0});
  p_.add_constraint(std::move(cr));
}

}  // namespace cosmos::opt
