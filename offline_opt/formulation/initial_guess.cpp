// Physically sensible initial guess (Drake found that a zero guess makes Ipopt look slow):
// the torso moves at the target speed at a standing height, the stance sole stays
// put, the swing sole travels on a raised cosine with clearance, legs by planar IK;
// velocities and accelerations by the transcription's D (so the defects hold exactly),
// torques and stance wrench from inverse dynamics (so eq. 2 holds exactly).
#include <cosmos/dyn/impact.hpp>
#include <cosmos/dyn/rbd.hpp>

#include <cmath>

#include "gait_problem.hpp"

namespace cosmos::opt {
namespace {

constexpr int kN = dyn::kNv;
constexpr int kU = dyn::kNj;
using V16 = Eigen::Matrix<double, kN, 1>;

// Sagittal IK of one leg for a flat sole at `sole` (world) below a hip at `hip`
// (world), torso upright, hip roll/yaw zero. Writes hip pitch, knee, ankle into q.
void leg_ik(const dyn::RobotModel& m, bool left, const Eigen::Vector3d& hip,
            const Eigen::Vector3d& sole, double foot_pitch, V16* q) {
  const int o = left ? dyn::kLHipRoll : dyn::kRHipRoll;
  const double l1 = m.links[o + 3].pos_in_parent.norm();  // hip pitch -> knee
  const double l2 = m.links[o + 4].pos_in_parent.norm();  // knee -> ankle
  const Eigen::Vector3d sp = m.sites[left ? dyn::kLSole : dyn::kRSole].pos;  // in foot frame
  const double c = std::cos(foot_pitch), s = std::sin(foot_pitch);
  const Eigen::Vector3d off(c * sp.x() + s * sp.z(), sp.y(), -s * sp.x() + c * sp.z());
  const Eigen::Vector3d a = sole - off - hip;  // ankle relative to hip
  const double xp = -a.x(), zp = -a.z();
  double d = std::hypot(xp, zp);
  d = std::min(d, 0.999 * (l1 + l2));
  const double c2 = std::clamp((d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1.0, 1.0);
  const double t2 = std::acos(c2);
  const double t1 = std::atan2(xp, zp) - std::atan2(l2 * std::sin(t2), l1 + l2 * std::cos(t2));
  (*q)(o + 2) = t1;
  (*q)(o + 3) = t2;
  (*q)(o + 4) = foot_pitch - t1 - t2;
}

}  // namespace

void GaitProblem::initial_guess() {
  Eigen::VectorXd x(p_.n());
  p_.initial_guess(x.data());
  const double v = g_.speed_mps, a = g_.slope_deg * M_PI / 180.0;
  const double ts = x(st_[0].ts), L = v * ts;
  const double zb = 0.5 * (g_.f.torso_z_range[0] + g_.f.torso_z_range[1]);
  const double h = g_.f.clearance_m + 0.03;
  V16 q0 = V16::Zero();
  dyn::Kinematics<double> k0;
  dyn::forward_kinematics(m_, q0, k0);
  const double hip_y = std::abs(k0.p[dyn::kLHipRoll].y());
  auto ground_z = [&](double px) { return px * std::tan(a); };
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    const double xs = s * L;  // stance sole x
    for (int k = 0; k < N_; ++k) {
      const double ph = 0.5 * (tr_.tau(k) + 1.0);  // phase in [0, 1]
      V16 q = V16::Zero();
      q(dyn::kBaseX) = xs - 0.5 * L + L * ph;
      q(dyn::kBaseY) = st_[0].left_stance ? -hip_y : hip_y;
      q(dyn::kBaseZ) = zb + ground_z(q(dyn::kBaseX));
      dyn::Kinematics<double> kk;
      dyn::forward_kinematics(m_, q, kk);
      const double side_st = si.left_stance ? 1 : -1;
      const double xsw = xs - L + 2 * L * 0.5 * (1 - std::cos(M_PI * ph));
      // The first stance sole is pinned at the origin: shift everything sideways.
      const double y0 = st_[0].left_stance ? -hip_y : hip_y;
      const Eigen::Vector3d pst(xs, y0 + side_st * hip_y, ground_z(xs));
      const Eigen::Vector3d psw(xsw, y0 - side_st * hip_y,
                                ground_z(xsw) + h * 4 * ph * (1 - ph) / std::cos(a));
      const int hst = si.left_stance ? dyn::kLHipPitch : dyn::kRHipPitch;
      const int hsw = si.left_stance ? dyn::kRHipPitch : dyn::kLHipPitch;
      leg_ik(m_, si.left_stance, kk.p[hst], pst, -a, &q);
      leg_ik(m_, !si.left_stance, kk.p[hsw], psw, -a, &q);
      x.segment(si.q + kN * k, kN) = q;
    }
  }
  // Velocities and accelerations consistent with the defects (LGL or HS).
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    Eigen::Map<Eigen::MatrixXd> Q(x.data() + si.q, kN, N_), QD(x.data() + si.qd, kN, N_),
        QDD(x.data() + si.qdd, kN, N_);
    QD = (2.0 / ts) * Q * tr_.D.transpose();
    QDD = (2.0 / ts) * QD * tr_.D.transpose();
  }
  // Torques and stance wrench from eq. (2), solved per node by least squares.
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    for (int k = 0; k < N_; ++k) {
      const V16 q = x.segment(si.q + kN * k, kN), qd = x.segment(si.qd + kN * k, kN),
                qdd = x.segment(si.qdd + kN * k, kN);
      V16 tau;
      dyn::inverse_dynamics(m_, q, qd, qdd, tau);
      dyn::Mat6N<double> J;
      dyn::site_jacobian6(m_, q, si.left_stance ? dyn::kLSole : dyn::kRSole, J);
      Eigen::Matrix<double, kN, kN> A = Eigen::Matrix<double, kN, kN>::Zero();
      for (int j = 0; j < kU; ++j) A(dyn::kLegOffset + j, j) = m_.gear[dyn::kLegOffset + j];
      A.rightCols(6) = J.transpose();
      const V16 sol = A.colPivHouseholderQr().solve(tau);
      for (int j = 0; j < kU; ++j)
        x(si.u + kU * k + j) = std::clamp(sol(j), -ex_.torque_max, ex_.torque_max);
      x.segment(si.lam + 6 * k, 6) = sol.tail(6);
    }
  }
  // Impulses: least squares of (A1) with the guessed velocities; post-impact velocity.
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    const V16 q = x.segment(si.q + kN * (N_ - 1), kN), qm = x.segment(si.qd + kN * (N_ - 1), kN);
    if (s + 1 == steps()) x.segment(si.qd_plus, kN) = qm;
    const V16 qp = x.segment(si.qd_plus, kN);
    dyn::MatN<double> M;
    dyn::mass_matrix(m_, q, M);
    dyn::Mat6N<double> J;
    dyn::site_jacobian6(m_, q, si.left_stance ? dyn::kRSole : dyn::kLSole, J);
    Eigen::Matrix<double, 6, 1> f = J.transpose().colPivHouseholderQr().solve(M * (qp - qm));
    f(2) = std::clamp(f(2), 0.0, g_.f.impact_force_max);
    x.segment(si.imp, 6) = f;
  }
  if (energy_ref_ >= 0)  // the objective's reference E: the first node's energy
    x(energy_ref_) = energy(x.segment(st_[0].q, kN), x.segment(st_[0].qd, kN));
  p_.set_initial_guess(x);
}

}  // namespace cosmos::opt
