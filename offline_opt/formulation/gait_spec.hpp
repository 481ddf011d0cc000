// What one gait asks of the formulation: its target (speed, slope) and the formulation's
// switches (FormulationOptions). Filled from the JSON configuration (app/config.hpp);
// offline_opt/README.md documents every key.
#pragma once

#include <array>
#include <string>

namespace cosmos::opt {

// Options that a gait entry may override (the formulation's switches).
struct FormulationOptions {
  int steps = 4;
  int nodes_per_step = 9;            // collocation nodes per step (odd: tau = 0 is a node)
  std::string transcription = "lgl";  // "lgl" or "hermite-simpson"
  double step_time_min = 0.3, step_time_max = 0.5;  // s (Table I)
  double clearance_m = 0.1;          // eq. (6), at half step
  double friction_mu = 0.7;          // eq. (12) and the stance force
  std::array<double, 2> torso_x_range{-0.25, 0.25};  // eq. (7), torso rel. stance sole, m
  std::array<double, 2> torso_y_range{-0.2, 0.2};
  std::array<double, 2> torso_z_range{0.48, 0.585};
  std::array<double, 2> swing_pitch_range{0.0, 0.3};  // eq. (8), rad, toe-up positive
  double torso_pitch_max = 0.2;      // eq. (9), rad
  double torso_roll_yaw_max = 0.2;   // not in the paper, rad
  double foot_separation_min = 0.1;  // lateral swing-stance sole distance, m (not in paper)
  // The first swing sole starts v t_s behind the stance sole and one hip width beside it,
  // and every swing sole lands v t_s ahead of the stance sole, each within this
  // tolerance, m (not in the paper; README "The start of the motion").
  double start_stance_tol_m = 0.02;
  double impact_force_max = 300;     // Table I (bounds on the impulse components, N s)
  double stance_force_max = 1000;    // N
  bool cop_in_sole = true;           // deviation: CoP inside the sole box
  // How the stance sole is held (README "Transcription"): "position" = pinned and flat at
  // every node (eqs. 3-4 at position level); "acceleration" = pinned at step 0's node 0,
  // J q̇ = 0 there (later steps: the impact's J q̇+ = 0), J q̈ + J̇ q̇ = 0 at every node;
  // "auto" = position for LGL, acceleration for Hermite-Simpson.
  std::string stance_constraint = "auto";
  bool stability_criterion = true;   // eq. (19)
  std::string objective = "energy";  // "energy" (eq. 20/27) or "speed_mse" (ablation b)
  bool periodicity = false;          // ablation c: stride-to-stride periodicity
  // Weight of the torque regulariser w sum_s sum_k w_k |u_sk|^2 added to the objective
  // (README deviation 9: the energy objective alone leaves the torques' null space free;
  // 1e-4 rather than 1e-5: docs/benchmarks.md "Torque regulariser weight").
  double torque_regularizer = 1e-4;
};

struct GaitSpec {
  std::string name;
  double speed_mps = 0;   // eq. (10) target
  double slope_deg = 0;   // ground inclination, uphill in +x
  FormulationOptions f;
  bool export_gait = true;
  std::string warm_start = "previous";  // "previous", "none" or an earlier gait's name
  std::string warm_start_from;          // trajectory JSON of an earlier run ("x"), primal only
};

}  // namespace cosmos::opt
