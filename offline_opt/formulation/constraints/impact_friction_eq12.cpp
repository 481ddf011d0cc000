// Eq. (12), the impact impulse inside the friction cone (inscribed pyramid), with its
// centre of pressure in the sole too (set "impact_friction").
#include "gait_problem.hpp"

#include <cmath>

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

void GaitProblem::add_impact_friction(int s) {
  const Ground g = ground_of(g_.slope_deg);
  const double mu = g_.f.friction_mu / std::sqrt(2.0);
  const StepIndex& si = st_[s];
  const std::string p = "/step" + std::to_string(s);
  auto cone = std::make_unique<LinearSet>(names::kImpactCone + p);
  auto row = [&](const Vec3& fa, const Vec3& ma) {
    std::vector<std::pair<int, double>> t;
    for (int i = 0; i < 3; ++i) t.push_back({si.imp + i, fa(i)}), t.push_back({si.imp + 3 + i, ma(i)});
    cone->add_row(t, 0.0, kInf, 5.0);
  };
  for (double sg : {1.0, -1.0}) {
    row(mu * g.n + sg * g.t, Vec3::Zero());
    row(mu * g.n + sg * g.l, Vec3::Zero());
    if (g_.f.cop_in_sole) {  // the same margin as the stance wrench (stance_wrench.cpp)
      row((ex_.sole_half_length - g_.f.cop_margin_m) * g.n, sg * g.l);
      row((ex_.sole_half_width - g_.f.cop_margin_m) * g.n, sg * g.t);
    }
    if (g_.f.yaw_moment_max_m > 0) row(g_.f.yaw_moment_max_m * g.n, sg * g.n);
  }
  p_.add_constraint(std::move(cone));
}

}  // namespace cosmos::opt
