// The first swing sole at the start of the motion (not in the paper; README "The start of
// the motion"): on the ground, flat, one step length behind the stance sole and one hip
// width beside it (set "initial_swing_foot"). Without it the first swing sole may start
// anywhere on the ground, and at slow speeds the solver starts (and keeps) the feet
// staggered 0.4 m apart.
#include "gait_problem.hpp"

#include <cmath>

#include "blocks.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// The first swing sole at the start of the motion (a normal walk's start): on the ground
// and flat (4), its offset from the stance sole along the slope plus v ts (0 when it is
// one step length behind), and its lateral distance from the stance sole.
// In: q, ts (17). Out: 6.
auto start_fn(const dyn::RobotModel* m, dyn::SiteId st, dyn::SiteId sw, Ground g, double v) {
  const double side = (sw == dyn::kLSole) ? 1.0 : -1.0;
  return [m, st, sw, g, v, side](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, load16(x), k);
    const dyn::Vec3<S> psw = dyn::site_position_k(*m, k, sw);
    const dyn::Vec3<S> d = psw - dyn::site_position_k(*m, k, st);
    y[0] = dot3(g.n, psw);
    flat_residuals(g, dyn::site_rotation_k(*m, k, sw), y + 1);
    y[4] = dot3(g.t, d) + v * x[kN];
    y[5] = side * d(1);
  };
}

}  // namespace

void GaitProblem::add_start() {
  const Ground g = ground_of(g_.slope_deg);
  const FormulationOptions& f = g_.f;
  const StepIndex& s0 = st_[0];
  const dyn::SiteId st = sole(s0.left_stance), sw = sole(!s0.left_stance);
  dyn::Kinematics<double> k0;
  dyn::forward_kinematics(m_, V16::Zero().eval(), k0);
  const double spacing = 2 * std::abs(k0.p[dyn::kLHipRoll].y());  // hip centres' width
  const double tol = f.start_stance_tol_m;
  auto fn = start_fn(&m_, st, sw, g, g_.speed_mps);
  auto start = make_block_set<17, 6, 8>(names::kStart, fn);
  start->set_passes(per_leg(0));
  start->add(cols_of<17>({{s0.q, kN}, {s0.ts, 1}}), fn, {0, 0, 0, 0, -tol, spacing - tol},
             {0, 0, 0, 0, tol, spacing + tol}, {0.05, 0.05, 0.05, 0.05, 0.05, 0.05});
  p_.add_constraint(std::move(start));
}

}  // namespace cosmos::opt
