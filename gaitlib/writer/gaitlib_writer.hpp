// Writes the committed, generated gait-library C header
// (gaitlib/include/cosmos_gaitlib.h) that the C controller includes.
//
// INTERFACE CONTRACT between offline_opt (which produces gaits) and rt_control
// (which consumes the header). offline_opt fills GaitData and Provenance and calls
// write_gaitlib_header(); nothing else writes the header. See docs/CONVENTIONS.md.
#pragma once

#include <array>
#include <string>
#include <vector>

struct mjModel_;

namespace cosmos {

// One optimised gait: ONE step of the 4-step solution (the one the controller
// replays; the library convention is LEFT leg in stance, the controller mirrors
// it for right stance). All trajectories are sampled uniformly in phase
// s = t / step_time in [0, 1] at the same number of samples (any count >= 2; the
// writer resamples to the header's fixed resolution RTC_GAIT_NPHASE).
struct GaitData {
  std::string name;                 // e.g. "level_0.50"
  double target_speed_mps = 0;      // the NLP's mean sagittal speed target
  double achieved_speed_mps = 0;    // mean CoG speed of the solution
  double slope_deg = 0;
  double step_time_s = 0;
  std::string status;               // Ipopt status, e.g. "Solve_Succeeded"
  int iterations = 0;
  double max_constraint_violation = 0;  // unscaled
  std::vector<double> energy_change_per_step_j;  // all 4 steps of the solve
  // Sagittal trajectories relative to the stance sole (x forward, z up), m / rad:
  std::vector<double> body_x, body_z, body_pitch;     // torso frame origin, torso pitch
  std::vector<double> swing_x, swing_z, swing_pitch;  // swing sole site, sole pitch
  std::vector<double> com_x, com_z;                   // whole-body CoM
  // Lateral (y left) relative to the stance sole, m:
  std::vector<double> swing_y, com_y;                 // swing sole site, whole-body CoM
  // Joint trajectories in docs/CONVENTIONS.md order (index 0..4 = stance leg here):
  std::vector<std::array<double, 10>> q, qd, tau;     // rad, rad/s, N m
};

struct Provenance {
  std::string model_hash;     // sha256 of models/cosmos.xml + the files it includes
  std::string generator;      // program and version, e.g. "offline_opt 0.1.0"
  std::string options_json;   // the config that produced it
  std::string ipopt_version;  // "" if no optimiser was involved
  std::string created_utc;
  std::string regenerate;     // the command that writes this header again, from the repo root
};

// Writes the header atomically (write_file_atomic: temp file, fsync, rename). Robot parameters (link
// geometry, masses, CoMs, joint axes, sites) are read from the model `m`
// (cosmos.xml). Returns "" on success, else a one-line error message.
std::string write_gaitlib_header(const mjModel_* m, const Provenance& prov,
                                 const std::vector<GaitData>& gaits,
                                 const std::string& path);

// sha256 over models/cosmos.xml and every file it includes, in a fixed order.
std::string model_hash(const std::string& cosmos_xml_path);

}  // namespace cosmos
