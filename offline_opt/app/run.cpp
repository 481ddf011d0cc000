#include "run.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cosmos::opt {

namespace {
// The multipliers a trajectory JSON stores next to "x" (a file may have none): true and *r
// filled when all three are there with the sizes of p.
bool load_multipliers(const nlohmann::json& j, const Problem& p, SolveResult* r) {
  // A file of a formulation without the energy reference variable (the last variable and
  // the last constraint row, see stored_x) has one entry less: its multipliers start at 0.
  auto get = [&](const char* key, int n, Eigen::VectorXd* v) {
    if (!j.contains(key) || !j[key].is_array()) return false;
    const size_t have = j[key].size();
    if (have != size_t(n) && !(have + 1 == size_t(n) && p.has_var("energy_ref"))) return false;
    const std::vector<double> a = j[key].get<std::vector<double>>();
    *v = Eigen::VectorXd::Zero(n);
    v->head(a.size()) = Eigen::Map<const Eigen::VectorXd>(a.data(), a.size());
    return true;
  };
  if (get("z_l", p.n(), &r->z_l) && get("z_u", p.n(), &r->z_u) && get("lambda", p.m(), &r->lambda))
    return true;
  r->lambda.resize(0);
  return false;
}
// res (solver_nlp()'s layout) in nlp()'s layout, the one every output and stored file uses;
// its violation re-checked on nlp() (the same rows, plus the defects the substitution
// solves, which hold to rounding).
SolveResult to_full_layout(const GaitProblem& gp, SolveResult res) {
  const ReducedProblem* red = gp.reduction();
  if (!red || res.x.size() != red->problem().n()) return res;
  res.x = red->expand(res.x);
  if (res.lambda.size() == red->problem().m() && res.z_l.size() == red->problem().n()) {
    Eigen::VectorXd zl, zu, lam;
    red->expand_duals(res.z_l, res.z_u, res.lambda, &zl, &zu, &lam);
    res.z_l = zl, res.z_u = zu, res.lambda = lam;
  }
  res.max_violation = gp.nlp().max_violation(res.x.data(), &res.worst_set);
  return res;
}

SolveResult to_solver_layout(const GaitProblem& gp, const SolveResult& res) {
  const ReducedProblem* red = gp.reduction();
  if (!red) return res;
  SolveResult r = res;  // a stored file's multipliers come without x (the start is set apart)
  if (res.x.size() == gp.nlp().n()) r.x = red->reduce(res.x);
  if (res.z_l.size() == gp.nlp().n() && res.z_u.size() == gp.nlp().n() &&
      res.lambda.size() == gp.nlp().m())
    red->reduce_duals(res.z_l, res.z_u, res.lambda, &r.z_l, &r.z_u, &r.lambda);
  return r;
}

// Ipopt on solver_nlp() from its start (and warm, nlp()'s layout, if given), polished when
// the unscaled check fails; the result in nlp()'s layout.
SolveResult solve_gait(GaitProblem& gp, const SolverOptions& so, const SolveResult* warm,
                       const char* label) {
  SolveResult w;
  if (warm) w = to_solver_layout(gp, *warm);
  SolveResult res = solve(gp.solver_nlp(), so, warm ? &w : nullptr);
  if (!(res.success && res.max_violation <= kMaxViolation))  // polish (adapter)
    res = polish(gp.solver_nlp(), so, std::move(res), kMaxViolation,
                 [&](int pass, const SolveResult& r) {
                   std::fprintf(stderr, "%s polish pass %d: %s, violation %.2e\n", label, pass,
                                r.status.c_str(), r.max_violation);
                 });
  return to_full_layout(gp, std::move(res));
}
}  // namespace

std::vector<GaitOutcome> run_all(
    const Config& cfg, const dyn::RobotModel& m, const RobotExtras& ex,
    const std::function<void(const std::vector<GaitOutcome>&)>& after_each) {
  std::vector<GaitOutcome> out;
  const GaitOutcome* prev = nullptr;
  for (size_t i = 0; i < cfg.gaits.size(); ++i) {
    GaitOutcome o;
    o.spec = cfg.gaits[i];
    GaitProblem gp(m, ex, o.spec);
    gp.set_threads(cfg.threads);
    SolverOptions so = solver_options(cfg);
    char label[128];
    std::snprintf(label, sizeof label, "[%zu/%zu %s]", i + 1, cfg.gaits.size(), o.spec.name.c_str());
    so.progress_label = label;
    SolveResult stored;  // a warm_start_from solution with its multipliers, if it has them
    SolveResult recorded;  // the status, iterations and time its own run recorded
    if (o.spec.warm_start != "previous" && o.spec.warm_start != "none") {  // by name
      prev = nullptr;
      for (const GaitOutcome& e : out)
        if (e.spec.name == o.spec.warm_start) prev = &e;
    }
    const bool same_shape = prev && prev->converged && prev->result.x.size() == gp.nlp().n() &&
                            prev->result.lambda.size() == gp.nlp().m();
    if (o.spec.warm_start != "none" && same_shape) {
      gp.set_initial_guess(prev->result.x);
      so.warm_start = true;
      o.warm = true;
    } else if (!o.spec.warm_start_from.empty()) {
      // Primal start from an earlier run's solution (no multipliers in the file).
      std::ifstream f(o.spec.warm_start_from);
      const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
      Eigen::VectorXd xs;
      if (!j.is_discarded() && stored_x(j, gp, &xs)) {
        gp.set_initial_guess(xs);
        o.warm = true;
        so.warm_start = load_multipliers(j, gp.nlp(), &stored);
        recorded.status = j.value("status", std::string());
        recorded.iterations = j.value("iterations", 0);
        recorded.solve_time_s = j.value("solve_time_s", 0.0);
      } else {
        std::fprintf(stderr, "%s warm_start_from %s unusable (no x of size %d): cold start\n",
                     label, o.spec.warm_start_from.c_str(), gp.nlp().n());
      }
    }
    std::fprintf(stderr, "%s n=%d m=%d nnz=%d %s start\n", label, gp.solver_nlp().n(),
                 gp.solver_nlp().m(), gp.solver_nlp().nnz(), o.warm ? "warm" : "cold");
    if (cfg.evaluate_only) {
      // Analysis of a stored solution: no Ipopt, never counted as converged.
      o.result.status = o.warm ? "evaluate_only" : "evaluate_only_without_solution";
      o.result.x.resize(gp.nlp().n());
      gp.nlp().initial_guess(o.result.x.data());
      o.result.max_violation = gp.nlp().max_violation(o.result.x.data(), &o.result.worst_set);
      // A solution its run recorded as Solve_Succeeded counts as converged (and can be
      // exported) only if it is still feasible, unscaled, under the current formulation.
      if (recorded.status == "Solve_Succeeded") {
        o.result.status = recorded.status + " (stored, re-evaluated)";
        o.result.success = true;
        o.result.iterations = recorded.iterations;
        o.result.solve_time_s = recorded.solve_time_s;
      }
    } else {
      const SolveResult* warm = stored.lambda.size() ? &stored : same_shape ? &prev->result : nullptr;
      o.result = solve_gait(gp, so, (o.warm && so.warm_start) ? warm : nullptr, label);
    }
    o.converged = o.result.success && o.result.max_violation <= kMaxViolation;
    if (o.result.x.size() == gp.nlp().n()) {
      o.solution = analyse(gp, o.result.x);
      if (cfg.accuracy_check) o.accuracy = integrate_check(gp, o.result.x);
    }
    std::fprintf(stderr, "%s %s: %s, %d iterations, %.2f s, max violation %.2e (%s), speed %.3f m/s\n",
                 label, o.converged ? "converged" : "NOT CONVERGED", o.result.status.c_str(),
                 o.result.iterations, o.result.solve_time_s, o.result.max_violation,
                 o.result.worst_set.c_str(), o.solution.achieved_speed_mps);
    out.push_back(std::move(o));
    prev = &out.back();
    if (after_each) after_each(out);
  }
  return out;
}

std::string report_json(const Config& cfg, const std::vector<GaitOutcome>& out) {
  nlohmann::json j;
  j["generator"] = "offline_opt 0.1.0";
  j["ipopt_version"] = ipopt_version();
  j["config"] = cfg.path;
  j["hessian_approximation"] = cfg.hessian;
  j["gaits"] = nlohmann::json::array();
  for (const auto& o : out) {
    nlohmann::json g;
    g["name"] = o.spec.name;
    g["status"] = o.result.status;
    g["converged"] = o.converged;
    g["warm_started"] = o.warm;
    g["iterations"] = o.result.iterations;
    g["solve_time_s"] = o.result.solve_time_s;
    g["solve_cpu_s"] = o.result.solve_cpu_s;  // process CPU (the machine is shared)
    g["max_constraint_violation"] = o.result.max_violation;
    g["most_violated_constraint"] = o.result.worst_set;
    g["objective"] = o.result.objective;
    g["target_speed_mps"] = o.spec.speed_mps;
    g["achieved_speed_mps"] = o.solution.achieved_speed_mps;
    g["slope_deg"] = o.spec.slope_deg;
    g["objective_kind"] = o.spec.f.objective;
    g["stability_criterion"] = o.spec.f.stability_criterion;
    g["periodicity"] = o.spec.f.periodicity;
    g["nodes_per_step"] = o.spec.f.nodes_per_step;
    g["transcription"] = o.spec.f.transcription;
    g["stance_constraint"] = stance_at_acceleration_level(o.spec.f) ? "acceleration" : "position";
    g["exported_step"] = o.solution.exported_step;
    g["mirror_asymmetry_m"] = o.solution.mirror_asymmetry_m;
    auto arr = [&](auto get) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& s : o.solution.steps) a.push_back(get(s));
      return a;
    };
    g["energy_change_per_step_j"] = arr([](const StepSummary& s) { return s.dE_k_swing + s.dE_k_impact; });
    g["delta_ek_swing_j"] = arr([](const StepSummary& s) { return s.dE_k_swing; });
    g["delta_ek_impact_j"] = arr([](const StepSummary& s) { return s.dE_k_impact; });
    g["motor_work_j"] = arr([](const StepSummary& s) { return s.motor_work; });
    g["delta_ep_j"] = arr([](const StepSummary& s) { return s.dE_p; });
    g["step_times_s"] = arr([](const StepSummary& s) { return s.step_time_s; });
    g["torso_speed_per_step_mps"] = arr([](const StepSummary& s) { return s.torso_speed; });
    g["stance_sole_velocity_max_per_step"] = arr([](const StepSummary& s) { return s.stance_vel_max; });
    g["stance_sole_acceleration_max_per_step"] = arr([](const StepSummary& s) { return s.stance_acc_max; });
    if (!o.accuracy.empty()) {
      nlohmann::json qa = nlohmann::json::array(), va = nlohmann::json::array();
      for (const auto& a : o.accuracy) qa.push_back(a.q_err), va.push_back(a.qd_err);
      g["integration_q_error_per_step"] = qa;
      g["integration_qd_error_per_step"] = va;
    }
    j["gaits"].push_back(g);
  }
  return j.dump(2) + "\n";
}

std::string trajectory_json(const GaitOutcome& o) {
  nlohmann::json j;
  j["name"] = o.spec.name;
  j["converged"] = o.converged;
  j["status"] = o.result.status;  // what the run recorded (evaluate_only re-export reads it)
  j["iterations"] = o.result.iterations;
  j["solve_time_s"] = o.result.solve_time_s;
  j["max_constraint_violation"] = o.result.max_violation;
  auto vec = [](const auto& v) {
    std::vector<double> r(v.data(), v.data() + v.size());
    return r;
  };
  nlohmann::json nodes = nlohmann::json::array();
  for (const auto& n : o.solution.nodes) {
    nlohmann::json a;
    a["t"] = n.t;
    a["step"] = n.step;
    a["q"] = vec(n.q);
    a["qd"] = vec(n.qd);
    a["u"] = vec(n.u);
    a["lambda"] = vec(n.lambda);
    a["com"] = vec(n.com);
    a["vcom"] = vec(n.vcom);
    a["lsole"] = vec(n.lsole);
    a["rsole"] = vec(n.rsole);
    a["lsole_v"] = vec(n.lsole_v);
    a["rsole_v"] = vec(n.rsole_v);
    a["energy"] = n.energy;
    a["ke"] = n.ke;
    nodes.push_back(a);
  }
  j["nodes"] = nodes;
  j["x"] = vec(o.result.x);  // the full solution vector (for re-analysis and warm starts)
  j["z_l"] = vec(o.result.z_l);  // bound and constraint multipliers (exact warm starts)
  j["z_u"] = vec(o.result.z_u);
  j["lambda"] = vec(o.result.lambda);
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : o.solution.steps)
    steps.push_back({{"step_time_s", s.step_time_s}, {"ke_start", s.ke_start},
                     {"ke_end_minus", s.ke_end_minus}, {"ke_end_plus", s.ke_end_plus}});
  j["steps"] = steps;
  return j.dump() + "\n";
}

}  // namespace cosmos::opt
