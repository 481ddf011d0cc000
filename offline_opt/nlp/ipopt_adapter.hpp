// Runs a cosmos::opt::Problem through Ipopt (3.11 headers in coin/, 3.13+ in
// coin-or/; the include path comes from the cosmos_ipopt CMake target).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "nlp.hpp"

namespace cosmos::opt {

struct SolverOptions {
  std::string hessian = "limited-memory";  // or "exact" (needs a Hessian: not provided)
  int max_iter = 3000;
  double tol = 1e-6;                 // Ipopt tol (scaled)
  double constr_viol_tol = 1e-7;     // unscaled-ish; we re-check unscaled afterwards
  int print_level = 0;               // Ipopt's own output (0 = silent)
  bool progress = true;              // one line per iteration on stderr
  std::string progress_label;        // prefix for progress lines
  bool timing_statistics = false;    // print_timing_statistics
  std::string derivative_test;       // "", "first-order"
  double derivative_test_tol = 1e-4;
  bool warm_start = false;           // use the multipliers below
  double max_cpu_time = 1e6;         // s
  int lbfgs_memory = 6;
  std::string mu_strategy = "adaptive";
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
};

// Solves p from its initial guess (and from warm multipliers if opts.warm_start).
SolveResult solve(const Problem& p, const SolverOptions& opts,
                  const SolveResult* warm = nullptr);

// Ipopt's version string, e.g. "3.11.9".
std::string ipopt_version();

}  // namespace cosmos::opt
