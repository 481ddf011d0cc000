// Exact vs limited-memory (L-BFGS) Hessian on the real gait NLP, in one run: per
// variant, Ipopt status, iterations, wall time, the wall time inside our evaluations
// (f/g/Jacobian and Hessian) and the rest (Ipopt's own work, mostly MUMPS), the
// unscaled violation and the achieved CoG speed. Medians over --repeat runs.
//
//   bench_hessian CONFIG.json [--warm SOLUTION.json] [--repeat N] [--variants a,b,...]
//                 [--print IPOPT_PRINT_LEVEL]   (> 0 also prints Ipopt's timing statistics)
//                 [--ipopt NAME=VALUE]...        (any Ipopt option, added to every variant)
//                 [--threads N]                  (Problem::set_threads: parallel evaluations)
//
// CONFIG: its first gait and formulation are used. SOLUTION: a trajectory JSON with
// "x" (e.g. offline_opt/results/library/level_0.90.json) for the warm variants.
#include <cosmos/dyn/model.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "config.hpp"
#include "gait_problem.hpp"
#include "robot.hpp"
#include "ipopt_adapter.hpp"
#include "solution.hpp"

using namespace cosmos::opt;

namespace {

struct Variant {
  const char* name;
  bool warm;
  std::function<void(SolverOptions*)> set;
};

void exact(SolverOptions* o) { o->hessian = "exact"; }

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {
      {"lbfgs", false, [](SolverOptions*) {}},
      {"exact", false, exact},
      {"exact_monotone", false, [](SolverOptions* o) { exact(o); o->mu_strategy = "monotone"; }},
      {"exact_gradscale", false, [](SolverOptions* o) { exact(o); o->nlp_scaling = "gradient-based"; }},
      {"exact_bp1e-4", false, [](SolverOptions* o) { exact(o); o->bound_push = 1e-4; }},
      {"exact_pivtol1e-4", false, [](SolverOptions* o) { exact(o); o->mumps_pivtol = 1e-4; }},
      {"exact_probing", false, [](SolverOptions* o) { exact(o); o->mu_oracle = "probing"; }},
      {"warm_lbfgs", true, [](SolverOptions* o) { o->bound_push = 1e-6; o->mu_init = 1e-4; }},
      {"warm_exact", true, [](SolverOptions* o) { exact(o); o->bound_push = 1e-6; o->mu_init = 1e-4; }},
      {"warm_exact_default", true, exact},
      {"warm_exact_mu1e-3", true, [](SolverOptions* o) { exact(o); o->bound_push = 1e-5; o->mu_init = 1e-3; }},
  };
  return v;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Median thread CPU time of fn over reps calls, s (CPU, not wall: the machine is shared).
double time_it(int reps, const std::function<void()>& fn) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const double t0 = cpu_s();
    fn();
    t.push_back(cpu_s() - t0);
  }
  return median(t);
}

void print_eval_costs(const Problem& p, const Eigen::VectorXd& x) {
  std::vector<double> jac(p.nnz()), hes(p.hess_nnz()), g(p.m()), grad(p.n());
  Eigen::VectorXd lam = Eigen::VectorXd::Ones(p.m());
  const double tg = time_it(5, [&] { p.constraints(x.data(), g.data()); p.cost(x.data()); });
  const double tj = time_it(5, [&] { p.jac_values(x.data(), jac.data()); p.cost_gradient(x.data(), grad.data()); });
  const double th = time_it(5, [&] { p.hess_values(x.data(), 1.0, lam.data(), hes.data()); });
  // Per constraint set and cost term: where the Hessian time goes (all > 0.05 ms).
  std::vector<std::pair<double, std::string>> per;
  std::vector<double> scratch(p.hess_nnz() + 100000);
  for (size_t i = 0; i < p.constraint_sets().size(); ++i) {
    const auto& c = *p.constraint_sets()[i];
    per.push_back({time_it(3, [&] { c.hessian(x.data(), lam.data() + p.row_offset(i), scratch.data()); }),
                   c.name()});
  }
  for (const auto& c : p.cost_terms())
    per.push_back({time_it(3, [&] { c->hessian(x.data(), 1.0, scratch.data()); }), "cost:" + c->name()});
  std::sort(per.rbegin(), per.rend());
  for (size_t i = 0; i < per.size() && per[i].first > 5e-5; ++i)
    std::printf("  Hessian of %-34s %8.2f ms\n", per[i].second.c_str(), per[i].first * 1e3);
  std::printf("problem: n %d, m %d, Jacobian nnz %d, Hessian nnz (lower) %d\n", p.n(), p.m(),
              p.nnz(), p.hess_nnz());
  std::printf("one evaluation (median of 5, thread CPU): f+g %.2f ms, grad+Jacobian %.2f ms, Hessian %.2f ms\n",
              tg * 1e3, tj * 1e3, th * 1e3);
  if (p.threads() > 1) {  // thread CPU misses the workers: wall clock here
    std::vector<double> tw;
    for (int r = 0; r < 5; ++r) {
      const double t0 = now_s();
      p.jac_values(x.data(), jac.data());
      const double t1 = now_s();
      p.hess_values(x.data(), 1.0, lam.data(), hes.data());
      tw.push_back(now_s() - t1);
      tw.push_back(t1 - t0);
    }
    std::vector<double> th_w, tj_w;
    for (size_t i = 0; i < tw.size(); i += 2) th_w.push_back(tw[i]), tj_w.push_back(tw[i + 1]);
    std::printf("with %d threads (median of 5, wall): Jacobian %.2f ms, Hessian %.2f ms\n", p.threads(),
                median(tj_w) * 1e3, median(th_w) * 1e3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_hessian CONFIG.json [--warm SOLUTION.json] [--repeat N] [--variants a,b] [--print IPOPT_PRINT_LEVEL] [--ipopt NAME=VALUE]...\n");
    return 2;
  }
  std::string warm_path, names = "lbfgs,exact";
  int repeat = 1, print_level = 0, threads = 1;
  std::vector<std::pair<std::string, std::string>> extra;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--warm") warm_path = argv[i + 1];
    else if (a == "--repeat") repeat = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--variants") names = argv[i + 1];
    else if (a == "--print") print_level = std::atoi(argv[i + 1]);
    else if (a == "--threads") threads = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--ipopt") {
      const std::string kv = argv[i + 1];
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) { std::fprintf(stderr, "bench_hessian: --ipopt wants NAME=VALUE, got %s\n", kv.c_str()); return 2; }
      extra.push_back({kv.substr(0, eq), kv.substr(eq + 1)});
    }
    else { std::fprintf(stderr, "bench_hessian: unknown option %s\n", a.c_str()); return 2; }
  }
  Config cfg;
  std::string err;
  if (!load_config(argv[1], &cfg, &err)) { std::fprintf(stderr, "bench_hessian: %s\n", err.c_str()); return 2; }
  cosmos::dyn::RobotModel model;
  RobotExtras ex;
  if (!load_robot(cfg.model, &model, &ex, &err)) { std::fprintf(stderr, "bench_hessian: %s\n", err.c_str()); return 2; }
  const GaitSpec spec = cfg.gaits.at(0);
  Eigen::VectorXd xwarm;
  if (!warm_path.empty()) {
    std::ifstream f(warm_path);
    const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
    if (j.is_discarded() || !j.contains("x")) { std::fprintf(stderr, "bench_hessian: %s: no \"x\"\n", warm_path.c_str()); return 2; }
    const GaitProblem gp(model, ex, spec);
    if (!stored_x(j, gp, &xwarm)) { std::fprintf(stderr, "bench_hessian: %s: x does not fit the problem (n = %d)\n", warm_path.c_str(), gp.nlp().n()); return 2; }
  }
  {
    GaitProblem gp(model, ex, spec);
    gp.set_threads(threads);
    Eigen::VectorXd x0(gp.solver_nlp().n());
    gp.solver_nlp().initial_guess(x0.data());
    print_eval_costs(gp.solver_nlp(), x0);
  }
  std::printf("gait %s: %.2f m/s, slope %.1f deg, %d steps x %d nodes, tol %g; %d run(s) per variant\n",
              spec.name.c_str(), spec.speed_mps, spec.slope_deg, spec.f.steps, spec.f.nodes_per_step,
              cfg.tol, repeat);
  std::printf("CPU seconds except wall_s; ipopt_s = cpu_s - eval1_s - hess_s (Ipopt + MUMPS)\n");
  std::printf("%-20s %-26s %6s %9s %9s %9s %9s %9s %9s %9s\n", "variant", "status", "iter", "wall_s",
              "cpu_s", "eval1_s", "hess_s", "ipopt_s", "viol", "speed");
  std::stringstream list(names);
  std::string name;
  while (std::getline(list, name, ',')) {
    const auto it = std::find_if(variants().begin(), variants().end(),
                                 [&](const Variant& v) { return name == v.name; });
    if (it == variants().end()) { std::fprintf(stderr, "bench_hessian: unknown variant %s\n", name.c_str()); return 2; }
    std::vector<double> wall, e1, eh, it_n;  // wall: here CPU s of the solve
    for (int r = 0; r < repeat; ++r) {
      GaitProblem gp(model, ex, spec);
      gp.set_threads(threads);
      if (it->warm) {
        if (xwarm.size() != gp.nlp().n()) { std::fprintf(stderr, "bench_hessian: warm x has %ld entries, problem n = %d\n", long(xwarm.size()), gp.nlp().n()); return 2; }
        gp.set_initial_guess(xwarm);
      }
      SolverOptions o = solver_options(cfg);
      o.hessian = SolverOptions().hessian;  // the variant decides (L-BFGS unless it says exact)
      o.progress = false;
      o.print_level = print_level;
      o.timing_statistics = print_level > 0;
      o.ipopt_options = extra;
      it->set(&o);
      // Over solver_nlp() (fewer variables with lgl-q; the same problem otherwise).
      SolveResult res = solve(gp.solver_nlp(), o);
      // As offline_opt does (run.cpp): a solution over 1e-6 unscaled is polished from itself
      // (ipopt_adapter's polish); its iterations and times count.
      res = polish(gp.solver_nlp(), o, std::move(res), 1e-6, [&](int pass, const SolveResult& pr) {
        std::printf("%-20s   polish %d: %s, %d iterations, viol %.1e\n", it->name, pass,
                    pr.status.c_str(), pr.iterations, pr.max_violation);
      });
      double speed = 0;
      if (res.x.size() == gp.solver_nlp().n()) speed = analyse(gp, gp.from_solver(res.x)).achieved_speed_mps;
      std::printf("%-20s %-26s %6d %9.2f %9.2f %9.2f %9.2f %9.2f %9.1e %9.4f\n", it->name, res.status.c_str(),
                  res.iterations, res.solve_time_s, res.solve_cpu_s, res.first_order_eval_s, res.hessian_eval_s,
                  res.solve_cpu_s - res.first_order_eval_s - res.hessian_eval_s, res.max_violation, speed);
      if (res.max_violation > 1e-6) std::printf("%-20s   worst: %s\n", it->name, res.worst_set.c_str());
      std::fflush(stdout);
      wall.push_back(res.solve_cpu_s);
      e1.push_back(res.first_order_eval_s);
      eh.push_back(res.hessian_eval_s);
      it_n.push_back(res.iterations);
    }
    if (repeat > 1)
      std::printf("%-20s %-26s %6.0f %9s %9.2f %9.2f %9.2f %9.2f   (medians)\n", it->name, "", median(it_n),
                  "", median(wall), median(e1), median(eh), median(wall) - median(e1) - median(eh));
  }
  return 0;
}
