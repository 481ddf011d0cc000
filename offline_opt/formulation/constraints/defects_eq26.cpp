// Eq. (26), the collocation defects of x = (q, q̇) with q̈ as the auxiliary variable:
// q -> q̇ (set "defect_position") and q̇ -> q̈ ("defect_velocity"), on the LGL nodes
// (nlp/lgl_defect.hpp) or with Hermite-Simpson (nlp/hs_defect.hpp). With "lgl-q" the
// solver's problem has no q̇, q̈ variables: they are (2/t_s) D q and (2/t_s)^2 D^2 q, which
// solve both defects exactly (add_substitution; "lgl-q-qdd" substitutes q̇ only).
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

// The defects solved for q̇ (and q̈) of every step: q̇_k = (2/t_s) sum_i D_ki q_i and
// q̈_k = (2/t_s)^2 sum_i (D^2)_ki q_i, so each node's derivatives read all of its step's q
// and no defect row couples the nodes' q̇. Step s's last q̇ after the impact is the next
// step's first (qd_plus), substituted with it; the last step's stays a variable.
void GaitProblem::add_substitution() {
  const Eigen::MatrixXd D2 = tr_.D * tr_.D;
  auto derivative = [&](const Eigen::MatrixXd& Dp, int power, const StepIndex& si) {
    std::vector<DerivedColumn> cols;
    for (int k = 0; k < N_; ++k)
      for (int j = 0; j < kN; ++j) {
        DerivedColumn c;
        c.t = si.ts;
        c.power = power;
        for (int i = 0; i < N_; ++i)
          if (Dp(k, i) != 0) c.terms.push_back({si.q + kN * i + j, Dp(k, i)});
        cols.push_back(std::move(c));
      }
    return cols;
  };
  std::vector<std::pair<std::string, std::vector<DerivedColumn>>> sub;
  std::vector<std::string> dropped;
  for (int s = 0; s < steps(); ++s) {
    const std::string p = "step" + std::to_string(s);
    sub.push_back({p + "/qd", derivative(tr_.D, 1, st_[s])});
    dropped.push_back(std::string(names::kDefectPos) + "/" + p);
    if (tr_.substituted >= 2) {
      sub.push_back({p + "/qdd", derivative(D2, 2, st_[s])});
      dropped.push_back(std::string(names::kDefectVel) + "/" + p);
    }
  }
  reduced_ = std::make_unique<ReducedProblem>(p_, sub, dropped);
}

}  // namespace cosmos::opt
