// The decision variables of every step and their bounds (section 3.1, Table I, eq. (9)):
// step time, q, q̇, q̈ (auxiliary), torques, stance wrench, impact impulse, and the final
// post-impact velocity.
#include "gait_problem.hpp"

#include <algorithm>
#include <cmath>

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;

void GaitProblem::add_variables() {
  const FormulationOptions& f = g_.f;
  using Eigen::VectorXd;
  auto rep = [&](const VectorXd& v) {
    VectorXd r(v.size() * N_);
    for (int k = 0; k < N_; ++k) r.segment(k * v.size(), v.size()) = v;
    return r;
  };
  VectorXd qlo(kN), qhi(kN), vlo(kN), vhi(kN), ulo(kU), uhi(kU), llo(6), lhi(6);
  for (int i = 0; i < kN; ++i) {
    qlo(i) = std::isfinite(m_.q_lower[i]) ? m_.q_lower[i] : -kInf;
    qhi(i) = std::isfinite(m_.q_upper[i]) ? m_.q_upper[i] : kInf;
    const double vmax = i < 3 ? 5.0 : ex_.qvel_max;  // base linear speed: 5 m/s (loose)
    vlo(i) = -vmax;
    vhi(i) = vmax;
  }
  qlo(dyn::kBaseZ) = -1.0;  // loose: eq. (7) bounds the torso relative to the stance sole
  qhi(dyn::kBaseZ) = 2.0;
  qlo(dyn::kBasePitch) = -f.torso_pitch_max;  // eq. (9)
  qhi(dyn::kBasePitch) = f.torso_pitch_max;
  for (int i : {int(dyn::kBaseYaw), int(dyn::kBaseRoll)}) {
    qlo(i) = -f.torso_roll_yaw_max;
    qhi(i) = f.torso_roll_yaw_max;
  }
  // Knee-bend margin: the controller plays the gait through leg IK and joint PD, and at a
  // straight knee the leg's Jacobian is singular (the sole cannot move along the leg), so
  // both lose authority; without the bound the 1 m/s gait reaches q_knee = 0.10 rad.
  for (int i : {int(dyn::kLKnee), int(dyn::kRKnee)}) qlo(i) = std::max(qlo(i), f.knee_min_rad);
  if (f.hip_yaw_max_rad > 0)  // gait_spec.hpp: the controller holds the heading
    for (int i : {int(dyn::kLHipYaw), int(dyn::kRHipYaw)}) {
      qlo(i) = std::max(qlo(i), -f.hip_yaw_max_rad);
      qhi(i) = std::min(qhi(i), f.hip_yaw_max_rad);
    }
  for (int j = 0; j < kU; ++j) {
    ulo(j) = std::max(m_.tau_lower[dyn::kLegOffset + j], -ex_.torque_max);
    uhi(j) = std::min(m_.tau_upper[dyn::kLegOffset + j], ex_.torque_max);
  }
  for (int c = 0; c < 3; ++c) llo(c) = -f.stance_force_max, lhi(c) = f.stance_force_max;
  for (int c = 3; c < 6; ++c) llo(c) = -f.stance_force_max, lhi(c) = f.stance_force_max;
  VectorXd ilo = VectorXd::Constant(6, -f.impact_force_max), ihi = -ilo;
  ilo(2) = 0.0;  // Table I: F_imp,z in (0, 300)
  VectorXd qs = VectorXd::Constant(kN, 1.0), vs = VectorXd::Constant(kN, 2.0);
  VectorXd as = VectorXd::Constant(kN, 20.0), us = VectorXd::Constant(kU, 30.0);
  VectorXd ls(6), is = VectorXd::Constant(6, 5.0);
  ls << 100, 100, 300, 20, 20, 5;
  const double ts0 = std::clamp(0.4, f.step_time_min, f.step_time_max);
  for (int s = 0; s < f.steps; ++s) {
    StepIndex si;
    si.left_stance = (s % 2 == 0);
    const std::string p = "step" + std::to_string(s) + "/";
    si.ts = p_.add_variables(p + "ts", VectorXd::Constant(1, f.step_time_min),
                             VectorXd::Constant(1, f.step_time_max), VectorXd::Constant(1, ts0),
                             VectorXd::Constant(1, 0.4));
    si.q = p_.add_variables(p + "q", rep(qlo), rep(qhi), VectorXd::Zero(N_ * kN), rep(qs));
    si.qd = p_.add_variables(p + "qd", rep(vlo), rep(vhi), VectorXd::Zero(N_ * kN), rep(vs));
    si.qdd = p_.add_variables(p + "qdd", VectorXd::Constant(N_ * kN, -kInf),
                              VectorXd::Constant(N_ * kN, kInf), VectorXd::Zero(N_ * kN), rep(as));
    si.u = p_.add_variables(p + "u", rep(ulo), rep(uhi), VectorXd::Zero(N_ * kU), rep(us));
    si.lam = p_.add_variables(p + "lambda", rep(llo), rep(lhi), VectorXd::Zero(N_ * 6), rep(ls));
    si.imp = p_.add_variables(p + "impulse", ilo, ihi, VectorXd::Zero(6), is);
    st_.push_back(si);
  }
  for (int s = 0; s + 1 < f.steps; ++s) st_[s].qd_plus = st_[s + 1].qd;
  st_.back().qd_plus = p_.add_variables("final/qd_plus", vlo, vhi, VectorXd::Zero(kN), vs);
}

}  // namespace cosmos::opt
