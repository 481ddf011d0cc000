// Eq. (26), the collocation defects of x = (q, q̇) with q̈ as the auxiliary variable:
// q -> q̇ (set "defect_position") and q̇ -> q̈ ("defect_velocity"), on the LGL nodes
// (nlp/lgl_defect.hpp) or with Hermite-Simpson (nlp/hs_defect.hpp).
#include "gait_problem.hpp"

#include "hs_defect.hpp"
#include "lgl_defect.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

// Collocation defects y -> dy of one step (same row scale for either scheme).
void GaitProblem::add_defect_set(const std::string& name, int ts, int y, int dy, double scale) {
  if (tr_.kind == TranscriptionKind::kLgl)
    p_.add_constraint(std::make_unique<LglDefectSet>(name, tr_.D, ts, y, dy, scale));
  else
    p_.add_constraint(
        std::make_unique<HsDefectSet>(name, N_, tr_.interval_dtau(), ts, y, dy, scale));
}

void GaitProblem::add_defects(int s) {
  const StepIndex& si = st_[s];
  const std::string p = "/step" + std::to_string(s);
  add_defect_set(names::kDefectPos + p, si.ts, si.q, si.qd, 0.5);
  add_defect_set(names::kDefectVel + p, si.ts, si.qd, si.qdd, 2.0);
}

}  // namespace cosmos::opt
