// Eqs. (6)-(8) at every node: swing-sole clearance at mid step (6), the torso relative to
// the stance sole (7), the swing sole's toe-up pitch (8), and a minimum lateral distance
// between the soles (not in the paper) (set "swing_and_torso_path"). Eq. (9), the torso
// pitch, is a variable bound (variables.cpp).
#include "gait_problem.hpp"

#include <cmath>

#include "blocks.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// Swing path at a node: sole height above ground (eq. 6 at mid step), toe-up pitch
// sine (eq. 8), lateral distance from the stance sole; torso minus stance sole (eq. 7).
// In: q (16). Out: 6.
auto path_fn(const dyn::RobotModel* m, dyn::SiteId st, dyn::SiteId sw, Ground g) {
  const double side = (sw == dyn::kLSole) ? 1.0 : -1.0;
  return [m, st, sw, g, side](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, q, k);
    const dyn::Vec3<S> psw = dyn::site_position_k(*m, k, sw);
    const dyn::Vec3<S> pst = dyn::site_position_k(*m, k, st);
    y[0] = dot3(g.n, psw);
    y[1] = dot3(g.n, dyn::Vec3<S>(dyn::site_rotation_k(*m, k, sw).col(0)));
    y[2] = side * (psw(1) - pst(1));
    for (int i = 0; i < 3; ++i) y[3 + i] = q(dyn::kBaseX + i) - pst(i);
  };
}

}  // namespace

void GaitProblem::add_swing_and_torso_path(int s) {
  const Ground g = ground_of(g_.slope_deg);
  const FormulationOptions& f = g_.f;
  const StepIndex& si = st_[s];
  const dyn::SiteId st = sole(si.left_stance), sw = sole(!si.left_stance);
  auto path = make_block_set<16, 6, 8>(names::kPath + std::string("/step") + std::to_string(s),
                                       path_fn(&m_, st, sw, g));
  path->set_passes(per_leg(0));
  for (int k = 0; k < N_; ++k) {
    const bool interior = (k > 0 && k < N_ - 1);
    std::array<double, 6> lb{}, ub{}, sc{0.05, 0.05, 0.05, 0.05, 0.05, 0.05};
    lb[0] = interior ? (k == N_ / 2 ? f.clearance_m : 0.0) : -kInf;  // eq. (6)
    ub[0] = kInf;
    lb[1] = interior ? std::sin(f.swing_pitch_range[0]) : -kInf;    // eq. (8)
    ub[1] = interior ? std::sin(f.swing_pitch_range[1]) : kInf;
    lb[2] = interior ? f.foot_separation_min : -kInf;
    ub[2] = kInf;
    for (int i = 0; i < 3; ++i) {                                     // eq. (7)
      const auto& r = i == 0 ? f.torso_x_range : i == 1 ? f.torso_y_range : f.torso_z_range;
      lb[3 + i] = r[0];
      ub[3 + i] = r[1];
    }
    path->add(cols_of<16>({{si.q + kN * k, kN}}), path_fn(&m_, st, sw, g), lb, ub, sc);
  }
  p_.add_constraint(std::move(path));
}

}  // namespace cosmos::opt
