// The JSON configuration of one offline_opt run (see offline_opt/README.md for
// every key). Parsing never throws: errors come back as one line.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gait_spec.hpp"

namespace cosmos::opt {

struct Config {
  std::string path;          // the config file itself
  std::string text;          // its full text (provenance)
  std::string model;         // cosmos_opt.xml (16 coordinates), resolved path
  std::string sim_model;     // cosmos.xml (hash + header robot parameters), resolved path
  std::string header_out;    // "" = do not write a gait-library header; else path
  std::string hessian = "exact";  // measured better than "limited-memory" (docs/benchmarks.md: 0.20x iterations, 0.61x CPU cold)
  int max_iter = 3000;
  int lbfgs_memory = 6;                 // limited_memory_max_history
  std::string mu_strategy = "adaptive"; // or "monotone"
  double tol = 1e-4;              // Ipopt tol (scaled optimality); feasibility: constr_viol_tol
  double max_cpu_time_s = 600;
  bool timing_statistics = false;
  int threads = 1;  // evaluation threads (Problem::set_threads); BLAS always 1 (main.cpp)
  int print_level = 0;
  bool accuracy_check = false;   // forward-integrate each step's torques
  bool evaluate_only = false;    // no solve: analyse each gait's warm_start_from solution
  // Any further Ipopt option, name -> value as text ("ipopt_options": {"name": value});
  // applied after all of the above. main() checks them against Ipopt before solving.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  std::vector<GaitSpec> gaits;
};

// Every key the loader accepts, as one line of JSON: {"config": [top-level keys],
// "formulation": [keys of "formulation"], "gait": [keys of a gait entry]}, each sorted.
std::string config_keys_json();

// Parses the file; on failure returns false and sets *err to one line.
bool load_config(const std::string& path, Config* cfg, std::string* err);
// Same from a string; relative paths resolve against base_dir.
bool parse_config(const std::string& text, const std::string& base_dir, Config* cfg,
                  std::string* err);

}  // namespace cosmos::opt
