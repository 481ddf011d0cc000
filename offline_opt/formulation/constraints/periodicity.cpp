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

// Mirror symmetry of consecutive steps after the first (set "mirror_steps"): the state at
// the start of step s+1 is the state at the start of step s reflected in a vertical plane
// along the walk, with equal step times. The controller plays one left-stance step for
// both legs (the gait library holds one step), so a solution whose right step is not the
// mirror image of its left is not the gait it walks: with the torso below 0.56 m the
// 0.6-1.0 m/s gaits' steps 1 and 2 differed by 7-12 cm. Bounding the start states is
// enough: the steps then solve to mirror images (mirror_asymmetry_m 0 in every gait of
// the library), and mirroring every node as well left Ipopt more equalities than
// variables (the dynamics already fix the torques given the motion).
// Rows: y and its rate reflect about a free plane (the rate changes sign); the height
// above the ground, x rate, pitch and their rates are equal; yaw, roll and their rates
// change sign; the legs swap, with hip roll and yaw negated. x itself is free (the step's
// advance).
namespace {
int mirror_of(int j, double* sign) {
  *sign = 1.0;
  if (j == dyn::kBaseY || j == dyn::kBaseYaw || j == dyn::kBaseRoll) *sign = -1.0;
  if (j < dyn::kLegOffset) return j;
  const int leg = (j - dyn::kLegOffset) / 5, k = (j - dyn::kLegOffset) % 5;
  if (k < 2) *sign = -1.0;  // hip roll, hip yaw
  return dyn::kLegOffset + 5 * (1 - leg) + k;
}
}  // namespace

void GaitProblem::add_mirror_steps() {
  const Ground g = ground_of(g_.slope_deg);
  auto mir = std::make_unique<LinearSet>(names::kMirror);
  for (int s = 1; s + 1 < steps(); ++s) {
    const StepIndex &a = st_[s + 1], &b = st_[s];  // node 0 of each
    mir->add_row({{a.ts, 1.0}, {b.ts, -1.0}}, 0, 0, 0.1);
    for (int j = 0; j < kN; ++j) {
      double sg;
      const int m = mirror_of(j, &sg);
      if (j == dyn::kBaseZ) {  // n . (p_a - p_b) = 0, as periodicity
        mir->add_row({{a.q + dyn::kBaseX, g.n(0)}, {b.q + dyn::kBaseX, -g.n(0)},
                      {a.q + dyn::kBaseZ, g.n(2)}, {b.q + dyn::kBaseZ, -g.n(2)}}, 0, 0, 0.1);
      } else if (j != dyn::kBaseX && j != dyn::kBaseY) {
        mir->add_row({{a.q + j, 1.0}, {b.q + m, -sg}}, 0, 0, 0.1);
      }
      mir->add_row({{a.qd + j, 1.0}, {b.qd + m, -sg}}, 0, 0, 0.1);
    }
  }
  p_.add_constraint(std::move(mir));
}

}  // namespace cosmos::opt
