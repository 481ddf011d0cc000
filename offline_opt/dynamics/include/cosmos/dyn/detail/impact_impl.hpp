// Implementation of impact.hpp's templates (included at its end).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace cosmos {
namespace dyn {

template <int K>
bool impact_map(const RobotModel& m, const VecN<double>& q, const VecN<double>& qd_minus,
                const Eigen::Matrix<double, K, kNv>& J, VecN<double>& qd_plus,
                Eigen::Matrix<double, K, 1>& impulse) {
  // Schur complement of the KKT system (A3): D is SPD, so
  //   δF = -(J D^-1 J^T)^-1 J q̇-,  q̇+ = q̇- + D^-1 J^T δF.
  MatN<double> D;
  mass_matrix(m, q, D);
  const Eigen::LLT<MatN<double>> llt(D);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, kNv, K> DiJt = llt.solve(J.transpose());
  const Eigen::Matrix<double, K, K> A = J * DiJt;
  const Eigen::FullPivLU<Eigen::Matrix<double, K, K>> lu(A);
  if (!lu.isInvertible()) return false;
  impulse = -lu.solve(J * qd_minus);
  qd_plus = qd_minus + DiJt * impulse;
  return true;
}

}  // namespace dyn
}  // namespace cosmos
