// Reads the 16-coordinate model through MuJoCo: the dynamics library's tree plus the few
// numbers the formulation needs (RobotExtras: sole box, Table I limits, standing pose).
#pragma once

#include <cosmos/dyn/model.hpp>

#include <string>

#include "gait_problem.hpp"

namespace cosmos::opt {

// Loads the model and its extras; false + *err (one line) on failure.
bool load_robot(const std::string& mjcf, dyn::RobotModel* m, RobotExtras* ex, std::string* err);

}  // namespace cosmos::opt
