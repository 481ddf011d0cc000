// Export of converged gaits through the gait-library writer contract
// (gaitlib_writer.hpp, target cosmos_gaitlib_writer): one LEFT-stance step per gait.
#pragma once

#include <gaitlib_writer.hpp>

#include <string>
#include <vector>

#include "run.hpp"

namespace cosmos::opt {

// One left-stance step of a solved gait, sampled at `samples` phases (LGL interpolant).
// Trajectories are relative to the stance sole. Uses the middle left-stance step.
cosmos::GaitData gait_data(const GaitProblem& gp, const GaitOutcome& o, int samples = 51);

// Writes cfg.header_out from the converged outcomes (problems rebuilt from their specs).
// Returns "" or a one-line error. Never called when a gait to export failed.
std::string export_header(const Config& cfg, const dyn::RobotModel& m, const RobotExtras& ex,
                          const std::vector<GaitOutcome>& out);

}  // namespace cosmos::opt
