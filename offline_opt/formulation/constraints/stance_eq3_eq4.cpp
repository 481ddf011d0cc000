// Eqs. (3)-(4), the stance sole held on the ground: pinned and flat at every node
// (position level, set "stance_pinned"), or pinned at the first node with J q̇ = 0 there
// ("stance_velocity0") and J q̈ + J̇ q̇ = 0 at every node ("stance_acceleration").
#include "gait_problem.hpp"

#include "blocks.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// Stance sole pinned at a fixed point p0 and flat. In: q (16). Out: 6.
auto pin_abs_fn(const dyn::RobotModel* m, dyn::SiteId st, Ground g, Vec3 p0) {
  return [m, st, g, p0](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, q, k);
    const dyn::Vec3<S> p = dyn::site_position_k(*m, k, st);
    for (int i = 0; i < 3; ++i) y[i] = p(i) - p0(i);
    flat_residuals(g, dyn::site_rotation_k(*m, k, st), y + 3);
  };
}

// Stance sole at node k where it was at node 0, and flat. In: q_k, q_0 (32). Out: 6.
auto pin_rel_fn(const dyn::RobotModel* m, dyn::SiteId st, Ground g) {
  return [m, st, g](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> qk = load16(x), q0 = load16(x + kN);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, qk, k);
    const dyn::Vec3<S> p = dyn::site_position_k(*m, k, st);
    const dyn::Vec3<S> p0 = dyn::site_position(*m, q0, st);
    for (int i = 0; i < 3; ++i) y[i] = p(i) - p0(i);
    flat_residuals(g, dyn::site_rotation_k(*m, k, st), y + 3);
  };
}

// J(q) qd of a sole (6): eq. (3) at a node, also eq. (A2). In: q, qd (32).
auto sole_velocity_fn(const dyn::RobotModel* m, dyn::SiteId s) {
  return [m, s](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    dyn::Vec3<S> lin, ang;
    dyn::site_velocity(*m, load16(x), load16(x + kN), s, lin, ang);
    for (int i = 0; i < 3; ++i) y[i] = lin(i), y[3 + i] = ang(i);
  };
}

// Sole acceleration J(q) q̈ + J̇(q, q̇) q̇ (6: linear m/s^2; angular rad/s^2), eq. (4).
// In: q, qd, qdd (48).
auto sole_acceleration_fn(const dyn::RobotModel* m, dyn::SiteId s) {
  return [m, s](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qd = load16(x + kN), qdd = load16(x + 2 * kN);
    dyn::Mat6N<S> J;
    dyn::site_jacobian6(*m, q, s, J);
    dyn::Vec3<S> lin, ang;
    dyn::site_jdot_qdot(*m, q, qd, s, lin, ang);
    for (int c = 0; c < 6; ++c) {
      S r = c < 3 ? lin(c) : ang(c - 3);
      for (int i = 0; i < kN; ++i) r += J(c, i) * qdd(i);
      y[c] = r;
    }
  };
}

}  // namespace

void GaitProblem::add_stance(int s) {
  const Ground g = ground_of(g_.slope_deg);
  const FormulationOptions& f = g_.f;
  const StepIndex& si = st_[s];
  const dyn::SiteId st = sole(si.left_stance);
  const std::string p = "/step" + std::to_string(s);
  const bool acc_level = stance_at_acceleration_level(f);
  if (s == 0) {
    auto pin = make_block_set<16, 6, 8>(names::kStancePin + p, pin_abs_fn(&m_, st, g, Vec3::Zero()));
    pin->set_passes({orient_and_leg(0, si.left_stance)});
    for (int k = 0; k < (acc_level ? 1 : N_); ++k)
      pin->add_eq(cols_of<16>({{si.q + kN * k, kN}}), pin_abs_fn(&m_, st, g, Vec3::Zero()), 0.05);
    p_.add_constraint(std::move(pin));
    auto v0 = make_block_set<32, 6, 8, 16>(names::kStanceVel0, sole_velocity_fn(&m_, st));
    v0->set_passes({orient_and_leg(0, si.left_stance)});
    v0->add_eq(cols_of<32>({{si.q, kN}, {si.qd, kN}}), sole_velocity_fn(&m_, st), 0.1);
    p_.add_constraint(std::move(v0));
  } else if (!acc_level) {
    auto pin = make_block_set<32, 6, 8>(names::kStancePin + p, pin_rel_fn(&m_, st, g));
    pin->set_passes({orient_and_leg(0, si.left_stance), orient_and_leg(kN, si.left_stance)});
    for (int k = 1; k < N_; ++k)
      pin->add_eq(cols_of<32>({{si.q + kN * k, kN}, {si.q, kN}}), pin_rel_fn(&m_, st, g), 0.05);
    p_.add_constraint(std::move(pin));
  }
  if (acc_level) {
    // Index-reduced stance (README "Transcription"): HS's defects leave alternating
    // q̇, q̈ modes that position rows at the nodes do not see.
    auto acc = make_block_set<48, 6, 16, 32>(names::kStanceAcc + p, sole_acceleration_fn(&m_, st));
    acc->set_passes({state_pass<16>(0, si.left_stance, 3)});  // Galilean: no base velocity
    for (int k = 0; k < N_; ++k)
      acc->add_eq(cols_of<48>({{si.q + kN * k, kN}, {si.qd + kN * k, kN}, {si.qdd + kN * k, kN}}),
                  sole_acceleration_fn(&m_, st), 1.0);
    p_.add_constraint(std::move(acc));
  }
}

}  // namespace cosmos::opt
