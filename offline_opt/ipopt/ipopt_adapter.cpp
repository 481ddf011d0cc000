#include "ipopt_adapter.hpp"

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>
#include <IpoptConfig.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <dlfcn.h>
#include <unistd.h>

namespace cosmos::opt {
namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_Internal_Error";
  }
}

double cpu_s(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Adds the process CPU time of its scope to *acc, s (CPU: the machine is shared; process,
// not thread: with Problem::set_threads the evaluations run on several threads).
class Timer {
 public:
  explicit Timer(double* acc) : acc_(acc), t0_(cpu_s(CLOCK_PROCESS_CPUTIME_ID)) {}
  ~Timer() { *acc_ += cpu_s(CLOCK_PROCESS_CPUTIME_ID) - t0_; }

 private:
  double* acc_;
  double t0_;
};

class Tnlp : public Ipopt::TNLP {
 public:
  Tnlp(const Problem& p, const SolverOptions& o, const SolveResult* warm, SolveResult* out)
      : p_(p), o_(o), warm_(warm), out_(out),
        exact_(o.hessian == "exact" || o.derivative_test == "second-order" ||
               o.derivative_test == "only-second-order") {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = p_.n();
    m = p_.m();
    nnz_jac = p_.nnz();
    nnz_h = exact_ ? p_.hess_nnz() : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    p_.var_bounds(xl, xu);
    p_.con_bounds(gl, gu);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* zl,
                          Number* zu, Index m, bool init_l, Number* l) override {
    if (init_x) p_.initial_guess(x);
    if (init_z || init_l) {
      if (!warm_ || warm_->z_l.size() != n || warm_->lambda.size() != m) return false;
      if (init_z) {
        Eigen::Map<Eigen::VectorXd>(zl, n) = warm_->z_l;
        Eigen::Map<Eigen::VectorXd>(zu, n) = warm_->z_u;
      }
      if (init_l) Eigen::Map<Eigen::VectorXd>(l, m) = warm_->lambda;
    }
    return true;
  }

  bool get_scaling_parameters(Number& obj_scaling, bool& use_x, Index n, Number* xs,
                              bool& use_g, Index m, Number* gs) override {
    obj_scaling = 1.0;
    use_x = use_g = true;
    p_.var_scale(xs);
    for (Index i = 0; i < n; ++i) xs[i] = 1.0 / xs[i];
    p_.con_scale(gs);
    for (Index i = 0; i < m; ++i) gs[i] = 1.0 / gs[i];
    return true;
  }

  // Each evaluation adds its CPU time to out_->first_order_eval_s (the benchmark's split).
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    const Timer t(&out_->first_order_eval_s);
    f = p_.cost(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    const Timer t(&out_->first_order_eval_s);
    p_.cost_gradient(x, g);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const Timer t(&out_->first_order_eval_s);
    p_.constraints(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* r, Index* c,
                  Number* v) override {
    const Timer t(&out_->first_order_eval_s);
    if (!v) {
      p_.jac_pattern(r, c);
    } else {
      p_.jac_values(x, v);
    }
    return true;
  }

  // Lower triangle of obj_factor f + lambda . g (only with hessian_approximation exact).
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda,
              bool, Index, Index* r, Index* c, Number* v) override {
    if (!exact_) return false;
    const Timer t(&out_->hessian_eval_s);
    if (!v) {
      p_.hess_pattern(r, c);
    } else {
      p_.hess_values(x, obj_factor, lambda, v);
    }
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj, Number inf_pr,
                             Number inf_du, Number mu, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_->iterations = iter;
    if (o_.progress && (iter % 10 == 0))
      std::fprintf(stderr, "%s iter %4d  obj %12.5e  inf_pr %9.2e  inf_du %9.2e  mu %8.1e\n",
                   o_.progress_label.c_str(), iter, obj, inf_pr, inf_du, mu);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* zl,
                         const Number* zu, Index m, const Number*, const Number* l,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_->x = Eigen::Map<const Eigen::VectorXd>(x, n);
    out_->z_l = Eigen::Map<const Eigen::VectorXd>(zl, n);
    out_->z_u = Eigen::Map<const Eigen::VectorXd>(zu, n);
    out_->lambda = Eigen::Map<const Eigen::VectorXd>(l, m);
    out_->objective = obj;
  }

 private:
  const Problem& p_;
  const SolverOptions& o_;
  const SolveResult* warm_;
  SolveResult* out_;
  bool exact_;
};

}  // namespace

SolveResult polish(Problem& p, const SolverOptions& opts, SolveResult res, double max_violation,
                   const std::function<void(int pass, const SolveResult&)>& on_pass) {
  for (int pass = 0; pass < 2 && res.success && res.max_violation > max_violation; ++pass) {
    SolverOptions po = opts;
    po.constr_viol_tol = opts.constr_viol_tol * std::pow(0.01, pass + 1);
    po.warm_start = true;
    p.set_initial_guess(res.x);
    SolveResult next = solve(p, po, &res);
    if (on_pass) on_pass(pass + 1, next);
    next.iterations += res.iterations;
    next.solve_time_s += res.solve_time_s;
    next.solve_cpu_s += res.solve_cpu_s;
    next.first_order_eval_s += res.first_order_eval_s;
    next.hessian_eval_s += res.hessian_eval_s;
    res = std::move(next);
  }
  return res;
}

namespace {
// One option from its text, typed by Ipopt's registry (false: unknown or a bad value).
bool set_option(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app.RegOptions()->GetOption(name);
  if (!Ipopt::IsValid(reg)) return false;
  char* end = nullptr;
  switch (reg->Type()) {
    case Ipopt::OT_Integer: {
      const long i = std::strtol(value.c_str(), &end, 10);
      return !value.empty() && *end == '\0' &&
             app.Options()->SetIntegerValue(name, static_cast<Ipopt::Index>(i));
    }
    case Ipopt::OT_Number: {
      const double d = std::strtod(value.c_str(), &end);
      return !value.empty() && *end == '\0' && app.Options()->SetNumericValue(name, d);
    }
    default:
      return app.Options()->SetStringValue(name, value);
  }
}
}  // namespace

bool check_ipopt_options(const std::vector<std::pair<std::string, std::string>>& options,
                         std::string* err) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Jnlst()->DeleteAllJournals();  // its complaints would go to stdout
  for (const auto& [name, value] : options)
    if (!set_option(*app, name, value)) {
      *err = "ipopt_options." + name + " = \"" + value + "\" is not a valid Ipopt " +
             ipopt_version() + " option or value";
      return false;
    }
  return true;
}

void set_blas_threads(int threads) {
  using Fn = void (*)(int);
  if (auto fn = reinterpret_cast<Fn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) fn(threads);
}

std::string ipopt_version() {
#ifdef IPOPT_VERSION
  return IPOPT_VERSION;
#else
  return "unknown";
#endif
}

SolveResult solve(const Problem& p, const SolverOptions& o, const SolveResult* warm) {
  SolveResult res;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new Tnlp(p, o, warm, &res);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& opt = *app->Options();
  opt.SetIntegerValue("print_level", o.print_level);
  if ((o.hessian == "exact" || o.derivative_test.find("second") != std::string::npos) &&
      !p.has_hessian()) {
    res.status = "No_Exact_Hessian: " + p.hessian_missing();
    return res;
  }
  opt.SetStringValue("hessian_approximation", o.hessian);
  opt.SetIntegerValue("limited_memory_max_history", o.lbfgs_memory);
  opt.SetIntegerValue("max_iter", o.max_iter);
  opt.SetNumericValue("tol", o.tol);
  opt.SetNumericValue("constr_viol_tol", o.constr_viol_tol);
  opt.SetNumericValue("max_cpu_time", o.max_cpu_time);
  opt.SetStringValue("nlp_scaling_method", o.nlp_scaling);
  opt.SetStringValue("mu_strategy", o.mu_strategy);
  opt.SetStringValue("linear_solver", "mumps");
  if (o.bound_push > 0) {
    opt.SetNumericValue("bound_push", o.bound_push);
    opt.SetNumericValue("bound_frac", o.bound_push);
  }
  if (o.bound_relax_factor >= 0 || o.hessian == "exact")
    opt.SetNumericValue("bound_relax_factor", o.bound_relax_factor >= 0 ? o.bound_relax_factor : 1e-10);
  if (o.mumps_pivtol > 0) opt.SetNumericValue("mumps_pivtol", o.mumps_pivtol);
  if (o.mumps_mem_percent > 0) opt.SetIntegerValue("mumps_mem_percent", o.mumps_mem_percent);
  opt.SetIntegerValue("mumps_pivot_order", o.mumps_pivot_order);
  if (!o.mu_oracle.empty()) opt.SetStringValue("mu_oracle", o.mu_oracle);
  if (o.mu_init > 0) opt.SetNumericValue("mu_init", o.mu_init);
  opt.SetStringValue("sb", "yes");
  if (o.timing_statistics) opt.SetStringValue("print_timing_statistics", "yes");
  std::string dt_file;
  if (!o.derivative_test.empty()) {
    opt.SetStringValue("derivative_test", o.derivative_test);
    opt.SetNumericValue("derivative_test_tol", o.derivative_test_tol);
    opt.SetNumericValue("point_perturbation_radius", 0.0);
    dt_file = "/tmp/cosmos_dt_" + std::to_string(::getpid()) + ".txt";
    opt.SetStringValue("output_file", dt_file);
    opt.SetIntegerValue("file_print_level", 5);
    opt.SetIntegerValue("max_iter", 0);
  }
  if (o.warm_start && warm) {
    opt.SetStringValue("warm_start_init_point", "yes");
    opt.SetNumericValue("warm_start_bound_push", 1e-9);
    opt.SetNumericValue("warm_start_bound_frac", 1e-9);
    opt.SetNumericValue("warm_start_slack_bound_push", 1e-9);
    opt.SetNumericValue("warm_start_slack_bound_frac", 1e-9);
    opt.SetNumericValue("warm_start_mult_bound_push", 1e-9);
    opt.SetNumericValue("mu_init", 1e-6);
  }
  for (const auto& [name, value] : o.ipopt_options)
    if (!set_option(*app, name, value)) {
      res.status = "Invalid_Option: " + name;
      return res;
    }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    res.status = "Invalid_Option";
    return res;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_s(CLOCK_PROCESS_CPUTIME_ID);
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(nlp);
  res.solve_cpu_s = cpu_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
  res.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.status = status_name(st);
  res.success = (st == Ipopt::Solve_Succeeded);
  if (res.x.size() == p.n()) res.max_violation = p.max_violation(res.x.data(), &res.worst_set);
  if (!dt_file.empty()) {
    std::ifstream in(dt_file);
    std::string line;
    res.derivative_test_errors = -1;  // -1: the checker's verdict line was not found
    while (std::getline(in, line)) {
      if (line.find("No errors detected by derivative checker") != std::string::npos)
        res.derivative_test_errors = 0;
      const auto k = line.find("Derivative checker detected");
      if (k != std::string::npos)
        res.derivative_test_errors = std::atoi(line.c_str() + k + 28);
    }
    std::remove(dt_file.c_str());
  }
  return res;
}

}  // namespace cosmos::opt
