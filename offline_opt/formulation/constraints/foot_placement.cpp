// Where every swing sole lands (not in the paper; README): one step length (v t_s) ahead
// of the stance sole, within start_stance_tol_m (set "foot_placement"). With the start of
// the motion (start_of_motion.cpp) every step goes from v t_s behind to v t_s ahead.
#include "gait_problem.hpp"

#include "blocks.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// Where the swing sole lands (end of a step): its offset from the stance sole along the
// slope minus v ts (0 when it lands one step length ahead). In: q_end, ts (17). Out: 1.
auto placement_fn(const dyn::RobotModel* m, dyn::SiteId st, dyn::SiteId sw, Ground g, double v) {
  return [m, st, sw, g, v](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, load16(x), k);
    y[0] = dot3(g.t, dyn::Vec3<S>(dyn::site_position_k(*m, k, sw) - dyn::site_position_k(*m, k, st))) -
           v * x[kN];
  };
}

}  // namespace

void GaitProblem::add_foot_placement(int s) {
  const Ground g = ground_of(g_.slope_deg);
  const FormulationOptions& f = g_.f;
  const StepIndex& si = st_[s];
  const dyn::SiteId st = sole(si.left_stance), sw = sole(!si.left_stance);
  auto pl_fn = placement_fn(&m_, st, sw, g, g_.speed_mps);
  auto place = make_block_set<17, 1, 8>(names::kPlacement + std::string("/step") + std::to_string(s), pl_fn);
  place->set_passes(per_leg(0));
  place->add(cols_of<17>({{si.q + kN * (N_ - 1), kN}, {si.ts, 1}}), pl_fn, {-f.start_stance_tol_m},
             {f.start_stance_tol_m}, {0.05});
  p_.add_constraint(std::move(place));
}

}  // namespace cosmos::opt
