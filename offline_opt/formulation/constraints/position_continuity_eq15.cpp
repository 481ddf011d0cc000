// Eq. (15), the position part of the impact map (q+ = q-): the next step starts where
// this one ends (set "position_continuity").
#include "gait_problem.hpp"

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

void GaitProblem::add_position_continuity(int s) {
  const std::string p = "/step" + std::to_string(s);
  const int qe = st_[s].q + kN * (N_ - 1);
  auto cont = std::make_unique<LinearSet>(names::kContinuity + p);
  for (int j = 0; j < kN; ++j)
    cont->add_row({{st_[s + 1].q + j, 1.0}, {qe + j, -1.0}}, 0.0, 0.0, 0.1);
  p_.add_constraint(std::move(cont));
}

}  // namespace cosmos::opt
