// Runs a cosmos::opt::Problem through Ipopt (3.11 headers in coin/, 3.13+ in
// coin-or/; the include path comes from the cosmos_ipopt CMake target).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "nlp.hpp"

namespace cosmos::opt {

struct SolverOptions {
  std::string hessian = "limited-memory";  // or "exact" (Problem::has_hessian() needed)
  int max_iter = 3000;
  double tol = 1e-6;                 // Ipopt tol (scaled)
  double constr_viol_tol = 1e-7;     // unscaled-ish; we re-check unscaled afterwards
  int print_level = 0;               // Ipopt's own output (0 = silent)
  bool progress = true;              // one line per iteration on stderr
  std::string progress_label;        // prefix for progress lines
  bool timing_statistics = false;    // print_timing_statistics
  std::string derivative_test;       // "", "first-order", "second-order"
  double derivative_test_tol = 1e-4;
  bool warm_start = false;           // use the multipliers below
  double max_cpu_time = 1e6;         // s
  int lbfgs_memory = 6;
  std::string mu_strategy = "adaptive";
  // Tuning knobs for the benchmark (0 / "" = Ipopt's default).
  std::string nlp_scaling = "user-scaling";  // or "gradient-based", "none"
  std::string mu_oracle;             // "quality-function", "probing", "loqo"
  double mu_init = 0;
  double bound_push = 0;             // also bound_frac
  double mumps_pivtol = 0;
  // Ipopt relaxes every bound by this factor (x max(1, |bound|), in scaled units), so a
  // row with scale 100 at its bound may end 1e-6 over it unscaled, and a polish pass does
  // not remove that. < 0 = auto: 1e-10 with the exact Hessian (its solves end on such
  // bounds), Ipopt's 1e-8 otherwise (keeps the L-BFGS results as they were).
  double bound_relax_factor = -1;
  int mumps_mem_percent = 0;
  // MUMPS fill-reducing ordering. 0 = AMD: MUMPS's automatic choice (7) picks METIS here,
  // which fills in badly around the energy reference's dense row (226 vs 30 ms per
  // factorization on the 4-step gait; docs/benchmarks.md "offline_opt: speed").
  int mumps_pivot_order = 0;
  // Any other Ipopt option, name -> value as text (set after everything above, so it
  // wins): an integer text goes to an integer option, a number to a numeric one, else a
  // string option. solve() fails with status "Invalid_Option: NAME" if Ipopt refuses one.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
};

struct SolveResult {
  std::string status;  // Ipopt ApplicationReturnStatus, e.g. "Solve_Succeeded"
  bool success = false;
  int iterations = 0;
  double solve_time_s = 0;
  double objective = 0;
  double max_violation = 0;  // unscaled, recomputed from the solution
  std::string worst_set;     // the constraint set with max_violation
  Eigen::VectorXd x, z_l, z_u, lambda;
  int derivative_test_errors = -1;  // only when derivative_test is set: parsed count
  double solve_cpu_s = 0;         // process CPU s of the solve (all threads: BLAS may add some)
  double first_order_eval_s = 0;  // CPU s in f, grad f, g, Jacobian evaluations
  double hessian_eval_s = 0;      // CPU s in exact-Hessian evaluations
};

// Solves p from its initial guess (and from warm multipliers if opts.warm_start).
SolveResult solve(const Problem& p, const SolverOptions& opts,
                  const SolveResult* warm = nullptr);

// Ipopt 3.11 tests constr_viol_tol on the user-scaled rows, so a successful solve can
// still be over max_violation unscaled. Re-solves p from res (primal + dual) with a 100x,
// then 10^4x tighter constr_viol_tol while that holds; iterations, times and evaluation
// CPU add up in the result. on_pass (may be empty) sees each pass's own result.
SolveResult polish(Problem& p, const SolverOptions& opts, SolveResult res, double max_violation,
                   const std::function<void(int pass, const SolveResult&)>& on_pass = {});

// Checks option names, types and values against Ipopt's registry without solving:
// false and *err = one line naming the first bad option.
bool check_ipopt_options(const std::vector<std::pair<std::string, std::string>>& options,
                         std::string* err);

// Threads of the BLAS under MUMPS, if it is OpenBLAS (found at run time; else no-op).
// Its default is one per core, and its idle threads spin: on a shared or busy machine
// 1 is faster (docs/benchmarks.md).
void set_blas_threads(int threads);

// Ipopt's version string, e.g. "3.11.9".
std::string ipopt_version();

}  // namespace cosmos::opt
