// The stance wrench λ of eq. (2): unilateral and inside the friction cone [46] (inscribed
// pyramid, the paper's eq. (12) applied to the stance force) and, by default, its centre of
// pressure inside the sole box (set "stance_wrench"; README: deviation from the paper).
#include "gait_problem.hpp"

#include <cmath>

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

void GaitProblem::add_stance_wrench(int s) {
  const Ground g = ground_of(g_.slope_deg);
  const FormulationOptions& f = g_.f;
  const StepIndex& si = st_[s];
  const std::string p = "/step" + std::to_string(s);
  auto w = std::make_unique<LinearSet>(names::kWrench + p);
  const double mu = f.friction_mu / std::sqrt(2.0);
  // The CoP stays cop_margin_m inside the sole's edges, along and across the foot. A CoP
  // on the edge is the limit of a foot about to tip: any disturbance of the replay (model
  // error, the controller's tracking error, the impact) rolls the foot about that edge.
  // Without the margin the optimiser put the CoP on the lateral edge at 28 of 36 nodes of
  // the 1 m/s gait, and the open-loop MuJoCo replay diverged through the impact; with the
  // sole shrunk to 80 % that divergence halved (issue 14).
  const double hl = ex_.sole_half_length - f.cop_margin_m;
  const double hw = ex_.sole_half_width - f.cop_margin_m;
  for (int k = 0; k < N_; ++k) {
    const int c = si.lam + 6 * k;
    auto row = [&](const Vec3& fa, const Vec3& ma) {
      std::vector<std::pair<int, double>> t;
      for (int i = 0; i < 3; ++i) t.push_back({c + i, fa(i)}), t.push_back({c + 3 + i, ma(i)});
      w->add_row(t, 0.0, kInf, 100.0);
    };
    row(g.n, Vec3::Zero());
    for (double sg : {1.0, -1.0}) {
      row(mu * g.n + sg * g.t, Vec3::Zero());
      row(mu * g.n + sg * g.l, Vec3::Zero());
      if (f.cop_in_sole) {
        row(hl * g.n, sg * g.l);  // |m_l| <= (hl - margin) f_n
        row(hw * g.n, sg * g.t);  // |m_t| <= (hw - margin) f_n
      }
      if (f.yaw_moment_max_m > 0) row(f.yaw_moment_max_m * g.n, sg * g.n);  // gait_spec.hpp
    }
  }
  p_.add_constraint(std::move(w));
}

}  // namespace cosmos::opt
