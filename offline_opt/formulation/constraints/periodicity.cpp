// Ablation (c) of Fig. 6 (not in the formulation proper): stride-to-stride periodicity of
// the state at step starts, every coordinate but the advance along the ground (set
// "periodicity"). The torso's height is periodic above the ground: on a slope the stride
// climbs (x_{s+2} - x_s) tan(slope), so the row is n . (p_{s+2} - p_s) = 0 in the x-z
// plane (on level ground z_{s+2} = z_s); an absolute z made every uphill gait infeasible.
#include "gait_problem.hpp"

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

void GaitProblem::add_periodicity() {
  const Ground g = ground_of(g_.slope_deg);
  auto per = std::make_unique<LinearSet>(names::kPeriodic);
  for (int s = 0; s + 2 < steps(); ++s)
    for (int j = 0; j < kN; ++j) {
      if (j == dyn::kBaseZ && g.n(0) != 0.0) {
        const int a = st_[s + 2].q, b = st_[s].q;
        per->add_row({{a + dyn::kBaseX, g.n(0)}, {b + dyn::kBaseX, -g.n(0)},
                      {a + dyn::kBaseZ, g.n(2)}, {b + dyn::kBaseZ, -g.n(2)}}, 0, 0, 0.1);
      } else if (j != dyn::kBaseX) {
        per->add_row({{st_[s + 2].q + j, 1.0}, {st_[s].q + j, -1.0}}, 0, 0, 0.1);
      }
      per->add_row({{st_[s + 2].qd + j, 1.0}, {st_[s].qd + j, -1.0}}, 0, 0, 0.1);
    }
  p_.add_constraint(std::move(per));
}

}  // namespace cosmos::opt
