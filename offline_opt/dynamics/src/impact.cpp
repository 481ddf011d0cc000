// Pinned-foot and free forward dynamics (double), for forward simulation and checks.
#include "cosmos/dyn/impact.hpp"

namespace cosmos {
namespace dyn {

void forward_dynamics(const RobotModel& m, const VecN<double>& q, const VecN<double>& qd,
                      const VecN<double>& tau, VecN<double>& qdd) {
  MatN<double> D;
  VecN<double> h;
  mass_matrix(m, q, D);
  bias_forces(m, q, qd, h);
  qdd = D.llt().solve(tau - h);
}

bool forward_dynamics_pinned(const RobotModel& m, const VecN<double>& q,
                             const VecN<double>& qd, const VecN<double>& tau, SiteId site,
                             VecN<double>& qdd, Eigen::Matrix<double, 6, 1>& lambda) {
  Kinematics<double> k;
  forward_kinematics(m, q, k);
  forward_velocity(m, qd, k);
  MatN<double> D;
  VecN<double> h;
  const VecN<double> zero = VecN<double>::Zero();
  mass_matrix_k(m, k, D);
  inverse_dynamics_k(m, k, qd, zero, h);
  Mat3N<double> Jp, Jr;
  site_jacobian_k(m, k, site, Jp, Jr);
  Mat6N<double> J;
  J << Jp, Jr;
  Vec3<double> al, aa;
  site_jdot_qdot_k(m, k, qd, site, al, aa);
  Eigen::Matrix<double, 6, 1> jdqd;
  jdqd << al, aa;
  // D q̈ = tau - h + J^T λ,  J q̈ = -J̇q̇  =>  (J D^-1 J^T) λ = -J̇q̇ - J D^-1 (tau - h).
  const Eigen::LLT<MatN<double>> llt(D);
  if (llt.info() != Eigen::Success) return false;
  const VecN<double> qdd_free = llt.solve(tau - h);
  const Eigen::Matrix<double, kNv, 6> DiJt = llt.solve(J.transpose());
  const Eigen::Matrix<double, 6, 6> A = J * DiJt;
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(A);
  if (!lu.isInvertible()) return false;
  lambda = lu.solve(-jdqd - J * qdd_free);
  qdd = qdd_free + DiJt * lambda;
  return true;
}

}  // namespace dyn
}  // namespace cosmos
