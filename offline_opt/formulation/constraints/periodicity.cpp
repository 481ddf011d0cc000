// Ablation (c) of Fig. 6 (not in the formulation proper): stride-to-stride periodicity of
// the state at step starts, every coordinate but x (set "periodicity").
#include "gait_problem.hpp"

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

void GaitProblem::add_periodicity() {
  auto per = std::make_unique<LinearSet>(names::kPeriodic);
  for (int s = 0; s + 2 < steps(); ++s)
    for (int j = 0; j < kN; ++j) {
      if (j != dyn::kBaseX)
        per->add_row({{st_[s + 2].q + j, 1.0}, {st_[s].q + j, -1.0}}, 0, 0, 0.1);
      per->add_row({{st_[s + 2].qd + j, 1.0}, {st_[s].qd + j, -1.0}}, 0, 0, 0.1);
    }
  p_.add_constraint(std::move(per));
}

}  // namespace cosmos::opt
