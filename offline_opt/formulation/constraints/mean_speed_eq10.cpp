// Eq. (10), the mean torso speed: sagittal = target per step, as (x_end - x_0) - v t_s = 0,
// and lateral = 0 over the whole motion (set "mean_speed").
#include "gait_problem.hpp"

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

void GaitProblem::add_mean_speed() {
  auto speed = std::make_unique<LinearSet>(names::kSpeed);
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    speed->add_row({{si.q + kN * (N_ - 1) + dyn::kBaseX, 1.0}, {si.q + dyn::kBaseX, -1.0},
                    {si.ts, -g_.speed_mps}},
                   0.0, 0.0, 0.1);
  }
  // eq. (10), lateral: zero mean lateral torso speed over the whole motion.
  speed->add_row({{st_.back().q + kN * (N_ - 1) + dyn::kBaseY, 1.0}, {st_[0].q + dyn::kBaseY, -1.0}},
                 0.0, 0.0, 0.1);
  p_.add_constraint(std::move(speed));
}

}  // namespace cosmos::opt
