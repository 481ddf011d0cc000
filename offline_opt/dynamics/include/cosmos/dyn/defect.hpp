// The stance-phase node residual of the paper's eqs. (2) and (4), templated so the NLP
// can differentiate it with value_and_jacobian. (The NLP may build its own blocks from
// rbd.hpp; this is the common one, and the one benchmarked.)
#pragma once

#include "cosmos/dyn/rbd.hpp"

namespace cosmos {
namespace dyn {

/// Rows of pinned_dynamics_residual.
constexpr int kPinnedResidualRows = kNv + 6;

/// r[0..16)  = D(q) q̈ + h(q, q̇) - B u - J(q)^T λ                       (eq. 2, N / N m)
/// r[16..22) = J(q) q̈ + J̇ q̇: linear (m/s^2) then angular (rad/s^2)     (eq. 4)
/// with J = site_jacobian6(stance), B u = gear * u on the 10 leg coordinates.
/// q, qd, qdd: 16 each; u: 10 motor torques (N m); lambda: 6 (force N, torque N m, world
/// frame, acting on the stance foot at the site); r: kPinnedResidualRows.
template <class S>
void pinned_dynamics_residual(const RobotModel& m, const S* q, const S* qd, const S* qdd,
                              const S* u, const S* lambda, SiteId stance, S* r) {
  VecN<S> qv, qdv, qddv, tau;
  for (int i = 0; i < kNv; ++i) {
    qv[i] = q[i];
    qdv[i] = qd[i];
    qddv[i] = qdd[i];
  }
  Kinematics<S> k;
  forward_kinematics(m, qv, k);
  forward_velocity(m, qdv, k);
  inverse_dynamics_k(m, k, qdv, qddv, tau);
  Mat3N<S> Jp, Jr;
  site_jacobian_k(m, k, stance, Jp, Jr);
  Vec3<S> f, n, al, aa;
  for (int i = 0; i < 3; ++i) {
    f[i] = lambda[i];
    n[i] = lambda[3 + i];
  }
  const VecN<S> Jtl = Jp.transpose() * f + Jr.transpose() * n;
  for (int i = 0; i < kNv; ++i) r[i] = tau[i] - Jtl[i];
  for (int j = 0; j < kNj; ++j) r[kLegOffset + j] -= m.gear[kLegOffset + j] * u[j];
  site_jdot_qdot_k(m, k, qdv, stance, al, aa);
  const Vec3<S> ap = Jp * qddv + al, ar = Jr * qddv + aa;
  for (int i = 0; i < 3; ++i) {
    r[kNv + i] = ap[i];
    r[kNv + 3 + i] = ar[i];
  }
}

}  // namespace dyn
}  // namespace cosmos
