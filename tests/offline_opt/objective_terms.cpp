// Prints, per gait of CONFIG solved into DIR (DIR/<gait>.json), the value of every cost
// term at the solution and the energy term's share of the objective, the step times (and
// whether a Table I bound is active), the smallest knee angle and the largest CoP offset
// as a fraction of the sole's half size, and the energy rate check: the motor power
// sum_j u_j qd_j (plus, on a slope, d/dt of m g (n - up).c, the objective's energy against
// the true one) against the transcription's derivative (2/t_s) D e of the node energies
// (largest difference and the power's RMS, W). Not a test: the figures of
// docs/benchmarks.md "offline_opt: regulariser", "offline_opt: energy objective form" and
// README "Current figures".
//   objective_terms CONFIG.json DIR
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config.hpp"
#include "gait_problem.hpp"
#include "robot.hpp"
#include "solution.hpp"

#include <cosmos/dyn/rbd.hpp>

using namespace cosmos::opt;
using V16 = Eigen::Matrix<double, 16, 1>;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: objective_terms CONFIG.json DIR\n");
    return 2;
  }
  Config cfg;
  std::string err;
  if (!load_config(argv[1], &cfg, &err)) return std::fprintf(stderr, "%s\n", err.c_str()), 2;
  cosmos::dyn::RobotModel m;
  RobotExtras ex;
  if (!load_robot(cfg.model, &m, &ex, &err)) return std::fprintf(stderr, "%s\n", err.c_str()), 2;
  std::printf("gait | energy form | regularizer | energy term | regulariser | energy share | step times s | min knee rad | max CoP/half-size (along, across) | t_s bound multiplier : objective's d/dt_s | max |P - (2/t_s) D e| W, RMS P W\n");
  for (const GaitSpec& g : cfg.gaits) {
    std::ifstream in(std::string(argv[2]) + "/" + g.name + ".json");
    if (!in) continue;
    nlohmann::json j;
    in >> j;
    GaitProblem gp(m, ex, g);
    Eigen::VectorXd x;
    if (!stored_x(j, gp, &x)) {
      std::printf("%s | solution does not fit\n", g.name.c_str());
      continue;
    }
    double e = 0, r = 0;
    for (const auto& c : gp.nlp().cost_terms()) {
      if (c->name() == "regularizer") r += c->value(x.data());
      else e += c->value(x.data());
    }
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(x.size());
    gp.nlp().cost_gradient(x.data(), grad.data());
    std::vector<double> zl = j.value("z_l", std::vector<double>{});
    std::string ts, why;
    double knee = 1e9, cl = 0, cw = 0;
    const Eigen::Vector3d n = gp.ground_normal();
    for (int s = 0; s < gp.steps(); ++s) {
      const double t = x(gp.step(s).ts);
      char b[32];
      const char* mark = t <= g.f.step_time_min + 1e-4 ? "(lo)" : t >= g.f.step_time_max - 1e-4 ? "(hi)" : "";
      std::snprintf(b, sizeof b, "%s%.3f%s", s ? "/" : "", t, mark);
      ts += b;
      // The lower bound's multiplier against the objective's explicit d/dt_s (eq. 27's
      // t_s/2 factor): equal if the bound is held by the objective's own t_s, larger if
      // by what the constraints make the other variables cost.
      if (static_cast<int>(zl.size()) == x.size()) {
        std::snprintf(b, sizeof b, "%s%.2g:%.2g", s ? "/" : "", zl[gp.step(s).ts], grad(gp.step(s).ts));
        why += b;
      }
      for (int k = 0; k < gp.nodes(); ++k) {
        const int q = gp.step(s).q + 16 * k;
        knee = std::min({knee, x(q + cosmos::dyn::kLKnee), x(q + cosmos::dyn::kRKnee)});
        const int l = gp.step(s).lam + 6 * k;
        const Eigen::Vector3d f = x.segment<3>(l), mo = x.segment<3>(l + 3);
        const double fn = f.dot(n);
        if (fn < 1.0) continue;
        const Eigen::Vector3d tt(n.z(), 0, -n.x()), ll(0, 1, 0);  // along, across (ground frame)
        cl = std::max(cl, std::abs(mo.dot(ll)) / (ex.sole_half_length * fn));
        cw = std::max(cw, std::abs(mo.dot(tt)) / (ex.sole_half_width * fn));
      }
    }
    // The energy rate check (costs/energy_objective_eq27.cpp, form "rate").
    const Eigen::Vector3d up = -m.gravity.normalized();
    const Eigen::Vector3d cs = m.total_mass * m.gravity.norm() * (n - up);
    double dmax = 0, p2 = 0, wsum = 0;
    const Transcription& tr = gp.transcription();
    for (int s = 0; s < gp.steps(); ++s) {
      const StepIndex& si = gp.step(s);
      Eigen::VectorXd e(gp.nodes()), P(gp.nodes());
      for (int k = 0; k < gp.nodes(); ++k) {
        const V16 q = x.segment<16>(si.q + 16 * k), qd = x.segment<16>(si.qd + 16 * k);
        e(k) = gp.energy(q, qd);
        P(k) = cs.dot(cosmos::dyn::com_velocity(m, q, qd));
        for (int j = 0; j < 10; ++j) P(k) += x(si.u + 10 * k + j) * qd(cosmos::dyn::kLegOffset + j);
      }
      const Eigen::VectorXd de = (2.0 / x(si.ts)) * (tr.D * e);
      dmax = std::max(dmax, (de - P).cwiseAbs().maxCoeff());
      for (int k = 0; k < gp.nodes(); ++k) p2 += x(si.ts) * tr.w(k) * P(k) * P(k), wsum += x(si.ts) * tr.w(k);
    }
    std::printf("%s | %s | %s %.0e | %.4g | %.4g | %.1f %% | %s | %.3f | %.3f, %.3f | z_l(ts):dJ/dts %s | %.3g, %.3g\n",
                g.name.c_str(), g.f.energy_form.c_str(), g.f.regularizer.c_str(), g.f.regularizer_weight, e, r,
                100 * e / (e + r), ts.c_str(), knee, cl, cw, why.c_str(), dmax, std::sqrt(p2 / wsum));
  }
  return 0;
}
