#include "solution.hpp"

#include <cosmos/dyn/rbd.hpp>

namespace cosmos::opt {
namespace {

constexpr int kN = dyn::kNv;
using V16 = Eigen::Matrix<double, kN, 1>;

// Lagrange basis of the LGL nodes at tau.
Eigen::VectorXd lagrange(const Eigen::VectorXd& nodes, double tau) {
  const int n = static_cast<int>(nodes.size());
  Eigen::VectorXd l = Eigen::VectorXd::Ones(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (j != i) l(i) *= (tau - nodes(j)) / (nodes(i) - nodes(j));
  return l;
}

double pitch_of(const Eigen::Matrix3d& R) { return std::atan2(-R(2, 0), R(0, 0)); }

}  // namespace

V16 interpolate(const GaitProblem& gp, const Eigen::VectorXd& x, int var, double ph) {
  const Eigen::VectorXd l = lagrange(gp.lgl().tau, 2 * ph - 1);
  V16 r = V16::Zero();
  for (int i = 0; i < gp.nodes(); ++i) r += l(i) * x.segment(var + kN * i, kN);
  return r;
}

Eigen::Matrix<double, 10, 1> interpolate_u(const GaitProblem& gp, const Eigen::VectorXd& x,
                                           int s, double ph) {
  const Eigen::VectorXd l = lagrange(gp.lgl().tau, 2 * ph - 1);
  Eigen::Matrix<double, 10, 1> r = Eigen::Matrix<double, 10, 1>::Zero();
  for (int i = 0; i < gp.nodes(); ++i) r += l(i) * x.segment(gp.step(s).u + 10 * i, 10);
  return r;
}

GaitSolution analyse(const GaitProblem& gp, const Eigen::VectorXd& x) {
  const dyn::RobotModel& m = gp.model();
  GaitSolution out;
  const int N = gp.nodes();
  double t0 = 0;
  for (int s = 0; s < gp.steps(); ++s) {
    const StepIndex& si = gp.step(s);
    const double ts = x(si.ts);
    StepSummary ss;
    ss.step_time_s = ts;
    for (int k = 0; k < N; ++k) {
      NodeSample n;
      n.step = s;
      n.t = t0 + 0.5 * ts * (gp.lgl().tau(k) + 1);
      n.q = x.segment(si.q + kN * k, kN);
      n.qd = x.segment(si.qd + kN * k, kN);
      n.u = x.segment(si.u + 10 * k, 10);
      n.lambda = x.segment(si.lam + 6 * k, 6);
      n.com = dyn::com_position(m, n.q);
      n.vcom = dyn::com_velocity(m, n.q, n.qd);
      n.lsole = dyn::site_position(m, n.q, dyn::kLSole);
      n.rsole = dyn::site_position(m, n.q, dyn::kRSole);
      Eigen::Vector3d ang;
      dyn::site_velocity(m, n.q, n.qd, dyn::kLSole, n.lsole_v, ang);
      dyn::site_velocity(m, n.q, n.qd, dyn::kRSole, n.rsole_v, ang);
      n.lsole_pitch = pitch_of(dyn::site_rotation(m, n.q, dyn::kLSole));
      n.rsole_pitch = pitch_of(dyn::site_rotation(m, n.q, dyn::kRSole));
      n.energy = gp.energy(n.q, n.qd);
      n.ke = dyn::kinetic_energy(m, n.q, n.qd);
      // eq. (17): motor work by LGL quadrature, B u . qd
      ss.motor_work += 0.5 * ts * gp.lgl().w(k) *
                       n.u.dot(n.qd.segment(dyn::kLegOffset, 10));
      out.nodes.push_back(n);
    }
    const NodeSample& a = out.nodes[out.nodes.size() - N];
    const NodeSample& b = out.nodes.back();
    const V16 qp = x.segment(si.qd_plus, kN);
    ss.ke_start = a.ke;
    ss.ke_end_minus = b.ke;
    ss.ke_end_plus = dyn::kinetic_energy(m, b.q, qp);
    ss.dE_k_swing = ss.ke_end_minus - ss.ke_start;
    ss.dE_k_impact = ss.ke_end_plus - ss.ke_end_minus;
    ss.dE_p = dyn::potential_energy(m, b.q) - dyn::potential_energy(m, a.q);
    ss.torso_speed = (b.q(dyn::kBaseX) - a.q(dyn::kBaseX)) / ts;
    out.steps.push_back(ss);
    t0 += ts;
  }
  out.total_time_s = t0;
  out.achieved_speed_mps = (out.nodes.back().com.x() - out.nodes.front().com.x()) / t0;
  return out;
}

}  // namespace cosmos::opt
