#include "solution.hpp"

#include <cosmos/dyn/impact.hpp>
#include <cosmos/dyn/rbd.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

namespace cosmos::opt {
namespace {

constexpr int kN = dyn::kNv;
using V16 = Eigen::Matrix<double, kN, 1>;

double pitch_of(const Eigen::Matrix3d& R) { return std::atan2(-R(2, 0), R(0, 0)); }

// The transcription's state interpolant of the 16-vector blocks y (with time derivative
// dy, used by HS's cubic Hermite) of a step of duration ts, at phase ph.
V16 interpolate_state(const GaitProblem& gp, const Eigen::VectorXd& x, int y, int dy, double ts,
                      double ph) {
  const Transcription& tr = gp.transcription();
  Eigen::VectorXd a, b;
  tr.state_basis(2 * ph - 1, &a, &b);
  V16 r = V16::Zero();
  for (int i = 0; i < gp.nodes(); ++i) r += a(i) * x.segment(y + kN * i, kN);
  if (tr.kind == TranscriptionKind::kHermiteSimpson)  // b: per dy/dtau = (ts/2) dy
    for (int i = 0; i < gp.nodes(); ++i) r += (0.5 * ts * b(i)) * x.segment(dy + kN * i, kN);
  return r;
}
}  // namespace

V16 interpolate_q(const GaitProblem& gp, const Eigen::VectorXd& x, int s, double ph) {
  const StepIndex& si = gp.step(s);
  return interpolate_state(gp, x, si.q, si.qd, x(si.ts), ph);
}

V16 interpolate_qd(const GaitProblem& gp, const Eigen::VectorXd& x, int s, double ph) {
  const StepIndex& si = gp.step(s);
  return interpolate_state(gp, x, si.qd, si.qdd, x(si.ts), ph);
}

Eigen::Matrix<double, 10, 1> interpolate_u(const GaitProblem& gp, const Eigen::VectorXd& x,
                                           int s, double ph) {
  const Eigen::VectorXd l = gp.transcription().control_basis(2 * ph - 1);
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
      n.t = t0 + 0.5 * ts * (gp.transcription().tau(k) + 1);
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
      // eq. (17): motor work by the transcription's quadrature, B u . qd
      ss.motor_work += 0.5 * ts * gp.transcription().w(k) *
                       n.u.dot(n.qd.segment(dyn::kLegOffset, 10));
      out.nodes.push_back(n);
    }
    const dyn::SiteId st = si.left_stance ? dyn::kLSole : dyn::kRSole;
    for (int k = 0; k < N; ++k) {
      const V16 q = x.segment(si.q + kN * k, kN), qd = x.segment(si.qd + kN * k, kN),
                qdd = x.segment(si.qdd + kN * k, kN);
      Eigen::Vector3d lin, ang;
      dyn::site_velocity(m, q, qd, st, lin, ang);
      ss.stance_vel_max = std::max({ss.stance_vel_max, lin.cwiseAbs().maxCoeff(), ang.cwiseAbs().maxCoeff()});
      dyn::Mat6N<double> J;
      dyn::site_jacobian6(m, q, st, J);
      dyn::site_jdot_qdot(m, q, qd, st, lin, ang);
      Eigen::Matrix<double, 6, 1> acc = J * qdd;
      acc.head<3>() += lin;
      acc.tail<3>() += ang;
      ss.stance_acc_max = std::max(ss.stance_acc_max, acc.cwiseAbs().maxCoeff());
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
  out.exported_step = exported_step(gp);
  out.mirror_asymmetry_m = mirror_asymmetry_m(gp, x, out.exported_step);
  return out;
}

std::vector<StepAccuracy> integrate_check(const GaitProblem& gp, const Eigen::VectorXd& x,
                                          double dt) {
  const dyn::RobotModel& m = gp.model();
  std::vector<StepAccuracy> out;
  for (int s = 0; s < gp.steps(); ++s) {
    const StepIndex& si = gp.step(s);
    const double ts = x(si.ts);
    const dyn::SiteId st = si.left_stance ? dyn::kLSole : dyn::kRSole;
    auto f = [&](double t, const V16& q, const V16& qd, V16* qdd) {
      const Eigen::Matrix<double, 10, 1> u = interpolate_u(gp, x, s, std::clamp(t / ts, 0.0, 1.0));
      V16 tau = V16::Zero();
      for (int j = 0; j < 10; ++j) tau(dyn::kLegOffset + j) = m.gear[dyn::kLegOffset + j] * u(j);
      Eigen::Matrix<double, 6, 1> lam;
      dyn::forward_dynamics_pinned(m, q, qd, tau, st, *qdd, lam);
    };
    V16 q = x.segment(si.q, kN), v = x.segment(si.qd, kN);
    const int n = std::max(1, static_cast<int>(std::ceil(ts / dt)));
    const double h = ts / n;
    for (int i = 0; i < n; ++i) {
      const double t = i * h;
      V16 a1, a2, a3, a4;
      f(t, q, v, &a1);
      const V16 q2 = q + 0.5 * h * v, v2 = v + 0.5 * h * a1;
      f(t + 0.5 * h, q2, v2, &a2);
      const V16 q3 = q + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
      f(t + 0.5 * h, q3, v3, &a3);
      const V16 q4 = q + h * v3, v4 = v + h * a3;
      f(t + h, q4, v4, &a4);
      q += h / 6 * (v + 2 * v2 + 2 * v3 + v4);
      v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    }
    const int e = gp.nodes() - 1;
    StepAccuracy a;
    a.q_err = (q - x.segment(si.q + kN * e, kN)).cwiseAbs().maxCoeff();
    a.qd_err = (v - x.segment(si.qd + kN * e, kN)).cwiseAbs().maxCoeff();
    out.push_back(a);
  }
  return out;
}

bool stored_x(const nlohmann::json& j, const GaitProblem& gp, Eigen::VectorXd* x) {
  if (!j.contains("x") || !j["x"].is_array()) return false;
  const std::vector<double> v = j["x"].get<std::vector<double>>();
  const int n = gp.nlp().n();
  if (int(v.size()) == n) {
    *x = Eigen::Map<const Eigen::VectorXd>(v.data(), n);
    return true;
  }
  // A solution without the energy objective's reference E (the last variable): E = the
  // first node's energy, which its constraint holds anyway.
  if (gp.energy_ref() != n - 1 || int(v.size()) != n - 1) return false;
  *x = Eigen::VectorXd::Zero(n);
  x->head(n - 1) = Eigen::Map<const Eigen::VectorXd>(v.data(), n - 1);
  const StepIndex& s0 = gp.step(0);
  (*x)(n - 1) = gp.energy(x->segment<16>(s0.q), x->segment<16>(s0.qd));
  return true;
}

SolverOptions solver_options(const Config& cfg) {
  SolverOptions so;
  so.hessian = cfg.hessian;
  so.max_iter = cfg.max_iter;
  so.tol = cfg.tol;
  so.print_level = cfg.print_level;
  so.timing_statistics = cfg.timing_statistics;
  so.max_cpu_time = cfg.max_cpu_time_s;
  so.lbfgs_memory = cfg.lbfgs_memory;
  so.mu_strategy = cfg.mu_strategy;
  so.ipopt_options = cfg.ipopt_options;
  return so;
}

int exported_step(const GaitProblem& gp) {
  int best = 0;
  for (int s = 0; s < gp.steps(); ++s)
    if (gp.step(s).left_stance && std::abs(s - (gp.steps() - 1) / 2.0) <
                                      std::abs(best - (gp.steps() - 1) / 2.0))
      best = s;
  return best;
}

namespace {
// Sagittal CoM and swing-sole x relative to step s's stance sole at phase ph, m.
std::pair<double, double> com_swing_x(const GaitProblem& gp, const Eigen::VectorXd& x, int s,
                                      double ph) {
  const dyn::RobotModel& m = gp.model();
  const StepIndex& si = gp.step(s);
  const dyn::SiteId st = si.left_stance ? dyn::kLSole : dyn::kRSole;
  const dyn::SiteId sw = si.left_stance ? dyn::kRSole : dyn::kLSole;
  const double x0 = dyn::site_position(m, V16(x.segment(si.q, kN)), st).x();
  const V16 q = interpolate_q(gp, x, s, ph);
  return {dyn::com_position(m, q).x() - x0, dyn::site_position(m, q, sw).x() - x0};
}
}  // namespace

double mirror_asymmetry_m(const GaitProblem& gp, const Eigen::VectorXd& x, int s) {
  if (s < 1) return 0;
  double worst = 0;
  for (int i = 0; i <= 10; ++i) {
    const auto a = com_swing_x(gp, x, s, i / 10.0), b = com_swing_x(gp, x, s - 1, i / 10.0);
    worst = std::max({worst, std::abs(a.first - b.first), std::abs(a.second - b.second)});
  }
  return worst;
}

}  // namespace cosmos::opt
