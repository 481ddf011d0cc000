// Eq. (11) at the end of every step: the swing sole lands on the ground, flat, with no
// tangential velocity and a non-positive normal one (set "touchdown").
#include "gait_problem.hpp"

#include "blocks.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// Touchdown of the swing sole, eq. (11) + on the ground and flat.
// In: q, qd (32). Out: height, 3 flat residuals, v_t, v_l, v_n (<= 0).
auto touchdown_fn(const dyn::RobotModel* m, dyn::SiteId sw, Ground g) {
  return [m, sw, g](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qd = load16(x + kN);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, q, k);
    dyn::forward_velocity(*m, qd, k);
    y[0] = dot3(g.n, dyn::site_position_k(*m, k, sw));
    flat_residuals(g, dyn::site_rotation_k(*m, k, sw), y + 1);
    dyn::Vec3<S> lin, ang;
    dyn::site_velocity_k(*m, k, sw, lin, ang);
    y[4] = dot3(g.t, lin);
    y[5] = dot3(g.l, lin);
    y[6] = dot3(g.n, lin);
  };
}

}  // namespace

void GaitProblem::add_touchdown(int s) {
  const Ground g = ground_of(g_.slope_deg);
  const StepIndex& si = st_[s];
  const std::string p = "/step" + std::to_string(s);
  const dyn::SiteId land = sole(!si.left_stance);
  const int qe = si.q + kN * (N_ - 1), qde = si.qd + kN * (N_ - 1);
  auto td = make_block_set<32, 7, 8, 16>(names::kTouchdown + p, touchdown_fn(&m_, land, g));
  td->set_passes({orient_and_leg(0, !si.left_stance)});
  std::array<double, 7> lb{}, ub{}, sc;
  sc.fill(0.1);
  lb[6] = -kInf;  // v_n <= 0
  td->add(cols_of<32>({{qe, kN}, {qde, kN}}), touchdown_fn(&m_, land, g), lb, ub, sc);
  p_.add_constraint(std::move(td));
}

}  // namespace cosmos::opt
