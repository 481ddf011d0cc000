// BOOTSTRAP gaits: a parametric stepping/walking pattern that stands in for the
// optimiser's gaits in bring-up without offline_opt. NOT optimised: every gait made here
// carries status "bootstrap_not_optimised" in the header's provenance.
#pragma once
#include <string>
#include <vector>

#include "gaitlib_writer.hpp"

namespace cosmos {

struct BootstrapOptions {
  std::vector<double> speeds_mps = {0.0, 0.1, 0.2, 0.3, 0.4};
  double step_time_s = 0.4;
  double body_height_m = 0.55;   // torso origin (hip centre) above the stance sole
  double swing_height_m = 0.05;  // peak sole lift
  int samples = 51;
  std::string to_json() const;
};

// Builds one gait per speed with the LIP-like body motion over the stance sole, a smooth
// swing-foot profile, joints from rtc_leg_ik and quasi-static torques from MuJoCo
// (gravity of the tree plus the body weight carried by the stance sole). m must be
// models/cosmos.xml. Returns "" or a one-line error.
std::string make_bootstrap_gaits(const mjModel_* m, const BootstrapOptions& opt,
                                 std::vector<GaitData>* out);

}  // namespace cosmos
