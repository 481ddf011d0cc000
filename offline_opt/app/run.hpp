// One offline_opt run: every gait of a Config solved in order (each warm-started
// from its neighbour when the problems have the same shape), DIR/report.json and
// DIR/<gait>.json written atomically.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "atomic_write.hpp"
#include "config.hpp"
#include "gait_problem.hpp"
#include "ipopt_adapter.hpp"
#include "robot.hpp"
#include "solution.hpp"

namespace cosmos::opt {

struct GaitOutcome {
  GaitSpec spec;
  SolveResult result;
  GaitSolution solution;
  bool converged = false;  // Solve_Succeeded and unscaled violation <= 1e-6
  bool warm = false;
  std::vector<StepAccuracy> accuracy;  // only with config accuracy_check
};

// Solves all gaits; progress on stderr. Returns the outcomes in config order.
// after_each (may be empty) sees the outcomes so far after every gait, so a long sweep
// can write its report incrementally.
std::vector<GaitOutcome> run_all(
    const Config& cfg, const dyn::RobotModel& m, const RobotExtras& ex,
    const std::function<void(const std::vector<GaitOutcome>&)>& after_each = {});

// Writes content to path: temp file in the same folder, fsync, rename, folder fsync.
using cosmos::write_file_atomic;

// report.json text and one gait's trajectory JSON text.
std::string report_json(const Config& cfg, const std::vector<GaitOutcome>& out);
std::string trajectory_json(const GaitOutcome& g);

constexpr double kMaxViolation = 1e-6;  // unscaled, the acceptance bound

}  // namespace cosmos::opt
