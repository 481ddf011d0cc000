// Rigid-body dynamics of the Cosmos biped in the 16 coordinates of the paper's eq. (1),
// templated on the scalar S (double, Dual<N>, or Eigen's AutoDiffScalar with a fixed-size
// derivative vector). Agrees with MuJoCo 2.2.2 on models/cosmos_opt.xml (tests in
// tests/offline_opt_dynamics). No heap allocation anywhere below.
//
// Frames and conventions
// - World frame: x forward, y left, z up; gravity = model.gravity.
// - Every vector returned is in world coordinates (as MuJoCo's site_xpos, mj_jacSite).
// - Rotations R map a frame's coordinates to world: x_world = R x_local.
// - Angular velocities are world-frame vectors (MuJoCo's cvel/jacr convention).
// - Torso orientation from q: R = Rz(q[kBaseYaw]) Ry(q[kBasePitch]) Rx(q[kBaseRoll]), the
//   free-joint quaternion qz(yaw)·qy(pitch)·qx(roll).
// - D(q) (paper eq. 2) = mass_matrix, INCLUDING joint armature on the diagonal (MuJoCo's
//   mj_fullM). h(q, q̇) = C(q, q̇) + G(q) = bias_forces (MuJoCo's qfrc_bias; armature
//   does not enter it). inverse_dynamics = D q̈ + h.
#pragma once

#include "cosmos/dyn/dual.hpp"
#include "cosmos/dyn/model.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

#include <array>

namespace cosmos {
namespace dyn {

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S> using VecN = Eigen::Matrix<S, kNv, 1>;        // 16
template <class S> using MatN = Eigen::Matrix<S, kNv, kNv>;      // 16 x 16
template <class S> using Mat3N = Eigen::Matrix<S, 3, kNv>;       // 3 x 16
template <class S> using Mat6N = Eigen::Matrix<S, 6, kNv>;       // 6 x 16

/// Per-link world quantities of one configuration (and optionally velocity). Fill it once
/// with forward_kinematics (+ forward_velocity) and pass it to the *_k functions to share
/// the work between several quantities of the same node.
template <class S>
struct Kinematics {
  std::array<Mat3<S>, kNv> R;     // link frame -> world rotation
  std::array<Vec3<S>, kNv> p;     // m, world position of the link origin (joint anchor)
  std::array<Vec3<S>, kNv> axis;  // unit, world joint axis of coordinate i
  // Filled by forward_velocity (valid only if has_velocity):
  std::array<Vec3<S>, kNv> w;     // rad/s, world angular velocity of link i
  std::array<Vec3<S>, kNv> v;     // m/s, world linear velocity of link i's origin
  bool has_velocity = false;
};

/// A set of links as a bit mask (bit i = link i); the default of the functions that take one.
constexpr unsigned kAllLinks = (1u << kNv) - 1;
/// The set with every ancestor of its links added (what their kinematics needs).
inline unsigned with_ancestors(const RobotModel& m, unsigned links);

// --- kinematics -------------------------------------------------------------------------
/// q: 16 coordinates (m, rad). Fills R, p, axis; clears has_velocity. With links, only those
/// links' entries (the set must hold every ancestor of its links: with_ancestors).
template <class S>
void forward_kinematics(const RobotModel& m, const VecN<S>& q, Kinematics<S>& k,
                        unsigned links = kAllLinks);
/// qd: 16 velocities (m/s, rad/s). Needs forward_kinematics first. Fills w, v (links as
/// forward_kinematics). qd may be plain doubles for a dual-number k (a virtual velocity).
template <class S, class T = S>
void forward_velocity(const RobotModel& m, const VecN<T>& qd, Kinematics<S>& k,
                      unsigned links = kAllLinks);

/// World position of a site, m (MuJoCo site_xpos).
template <class S>
Vec3<S> site_position(const RobotModel& m, const VecN<S>& q, SiteId s);
template <class S>
Vec3<S> site_position_k(const RobotModel& m, const Kinematics<S>& k, SiteId s);
/// Site axes -> world rotation (MuJoCo site_xmat, row-major there).
template <class S>
Mat3<S> site_rotation(const RobotModel& m, const VecN<S>& q, SiteId s);
template <class S>
Mat3<S> site_rotation_k(const RobotModel& m, const Kinematics<S>& k, SiteId s);
/// Site Jacobians (like mj_jacSite): v_site = Jp q̇ (m/s), ω = Jr q̇ (rad/s), 3 x 16 each.
template <class S>
void site_jacobian(const RobotModel& m, const VecN<S>& q, SiteId s, Mat3N<S>& Jp, Mat3N<S>& Jr);
template <class S>
void site_jacobian_k(const RobotModel& m, const Kinematics<S>& k, SiteId s, Mat3N<S>& Jp,
                     Mat3N<S>& Jr);
/// Stacked 6 x 16 contact Jacobian of a flat foot pinned in position and orientation:
/// rows 0-2 = Jp (linear, m/s), rows 3-5 = Jr (angular, rad/s), both world frame.
template <class S>
void site_jacobian6(const RobotModel& m, const VecN<S>& q, SiteId s, Mat6N<S>& J);
/// Site linear (m/s) and angular (rad/s) velocity, world frame: = Jp q̇, Jr q̇.
template <class S>
void site_velocity(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, SiteId s,
                   Vec3<S>& lin, Vec3<S>& ang);
template <class S>
void site_velocity_k(const RobotModel& m, const Kinematics<S>& k, SiteId s, Vec3<S>& lin,
                     Vec3<S>& ang);
/// J̇ q̇ of eq. (4) for a site: the site's classical linear acceleration (m/s^2) and its
/// angular acceleration (rad/s^2) at q̈ = 0, gravity excluded. So J q̈ + J̇ q̇ is the
/// site's acceleration, and a pinned foot needs J q̈ + J̇ q̇ = 0 (stack as lin; ang).
template <class S>
void site_jdot_qdot(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, SiteId s,
                    Vec3<S>& lin, Vec3<S>& ang);
template <class S>
void site_jdot_qdot_k(const RobotModel& m, const Kinematics<S>& k, const VecN<S>& qd, SiteId s,
                      Vec3<S>& lin, Vec3<S>& ang);

// --- dynamics ---------------------------------------------------------------------------
/// D(q), 16 x 16 symmetric, kg / kg m / kg m^2, armature included (CRBA).
template <class S>
void mass_matrix(const RobotModel& m, const VecN<S>& q, MatN<S>& M);
template <class S>
void mass_matrix_k(const RobotModel& m, const Kinematics<S>& k, MatN<S>& M);
/// h = C(q, q̇) q̇ + G(q), 16 generalised forces (N, N m) = MuJoCo's qfrc_bias (RNEA).
template <class S>
void bias_forces(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, VecN<S>& h);
/// tau = D(q) q̈ + h(q, q̇) (RNEA, O(n), armature included). For the swing-phase defect
/// of eq. (2): tau - B u - J^T λ = 0.
template <class S>
void inverse_dynamics(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd,
                      const VecN<S>& qdd, VecN<S>& tau);
/// Same, reusing forward_kinematics + forward_velocity already in k.
template <class S>
void inverse_dynamics_k(const RobotModel& m, const Kinematics<S>& k, const VecN<S>& qd,
                        const VecN<S>& qdd, VecN<S>& tau);
/// lam^T inverse_dynamics(q, qd, qdd) as a sum over links (virtual power: every link's
/// Newton-Euler force and moment at its CoG times its CoG velocity and angular velocity
/// when the joints move at lam, plus lam_i armature_i qdd_i), restricted to the links in
/// `links`. Over all links it is lam^T inverse_dynamics; over disjoint sets it adds up, and
/// each part reads only the coordinates of its links and their ancestors: e.g. one part
/// per leg for per-leg Hessian passes.
template <class S>
S inverse_dynamics_power(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd,
                         const VecN<S>& qdd, const VecN<double>& lam, unsigned links);

// --- centre of gravity, energy -----------------------------------------------------------
/// The lumped-body quantities of the paper's eq. (18).
template <class S>
struct Centroidal {
  double mass = 0;   // kg, total (the lumped mass m)
  Vec3<S> com;       // m, CoG position, world (MuJoCo subtree_com of the torso)
  Vec3<S> vcom;      // m/s, CoG velocity v_c, world
  Vec3<S> L;         // kg m^2/s, angular momentum about the CoG, world
  Mat3<S> I;         // kg m^2, composite rotational inertia about the CoG, world
                     //   (all links frozen in the current pose; armature excluded)
  Vec3<S> omega;     // rad/s, ω_c := I^{-1} L, the centroidal ("average") angular velocity
};
/// CoG position, m (world).
template <class S>
Vec3<S> com_position(const RobotModel& m, const VecN<S>& q);
/// CoG velocity, m/s (world).
template <class S>
Vec3<S> com_velocity(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd);
/// Everything eq. (18) needs. ½ m v_c·v_c + ½ ω_c·(I ω_c) is the kinetic energy of the
/// lumped rigid body; it is <= kinetic_energy (equal when the legs do not move relative
/// to the torso and the armature is zero).
template <class S>
void centroidal(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, Centroidal<S>& c);
template <class S>
void centroidal_k(const RobotModel& m, const Kinematics<S>& k, Centroidal<S>& c);
/// ½ m v_c·v_c + ½ ω_c·(I ω_c), J (the kinetic energy term of eq. 18).
template <class S>
S centroidal_kinetic_energy(const Centroidal<S>& c);
/// ½ q̇^T D(q) q̇, J (armature included, like MuJoCo's ½ q̇^T M q̇).
template <class S>
S kinetic_energy(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd);
template <class S>
S kinetic_energy_k(const RobotModel& m, const Kinematics<S>& k, const VecN<S>& qd);
/// -Σ m_i g·c_i, J (MuJoCo's energy[0]; zero at the world origin's height).
template <class S>
S potential_energy(const RobotModel& m, const VecN<S>& q);

}  // namespace dyn
}  // namespace cosmos

#include "cosmos/dyn/detail/rbd_impl.hpp"
