// The impact map of the paper's App. A.2, eqs. (A1)-(A3), and a pinned-foot forward
// dynamics, in double precision (for checks and forward simulation; the NLP poses the
// same equations as constraints with the templated functions of rbd.hpp).
#pragma once

#include "cosmos/dyn/rbd.hpp"

namespace cosmos {
namespace dyn {

/// Solves  [D  J^T] [q̇+ ]   [D q̇-]
///         [J   0 ] [-δF ] = [ 0  ]      i.e.  D (q̇+ - q̇-) = J^T δF,  J q̇+ = 0,
/// with D = D(q) (position is continuous through impact) and J the K x 16 contact
/// Jacobian of the landing foot (K = 6: flat foot pinned in position and orientation,
/// K = 3: point contact). δF: impulse, N s (rows 0-2) and N m s (rows 3-5), world frame.
/// Returns false (outputs untouched) if the KKT matrix is singular (J rank-deficient).
template <int K>
bool impact_map(const RobotModel& m, const VecN<double>& q, const VecN<double>& qd_minus,
                const Eigen::Matrix<double, K, kNv>& J, VecN<double>& qd_plus,
                Eigen::Matrix<double, K, 1>& impulse);

/// Forward dynamics with one foot site pinned (eqs. 2 and 4): solves
///   D q̈ + h = tau + J^T λ,  J q̈ + J̇ q̇ = 0
/// for q̈ (16) and the contact wrench λ (6: force N, torque N m, world, at the site),
/// J = site_jacobian6(site). tau: 16 generalised forces (0 on the base coordinates for
/// the robot: B u). Returns false if the KKT system is singular.
bool forward_dynamics_pinned(const RobotModel& m, const VecN<double>& q,
                             const VecN<double>& qd, const VecN<double>& tau, SiteId site,
                             VecN<double>& qdd, Eigen::Matrix<double, 6, 1>& lambda);

/// Unconstrained forward dynamics (flight): D q̈ + h = tau.
void forward_dynamics(const RobotModel& m, const VecN<double>& q, const VecN<double>& qd,
                      const VecN<double>& tau, VecN<double>& qdd);

}  // namespace dyn
}  // namespace cosmos

#include "cosmos/dyn/detail/impact_impl.hpp"
