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
  bool mirror_steps = false;         // steps 1.. each the mirror image of the one before
  // The regulariser added to the objective (README deviation 9: the energy objective alone
  // leaves a null space free): "torque" (sum w_k u^2), "torque_rate" (sum w_k (D u)^2) or
  // "joint_acceleration" (sum w_k q̈_joint^2), times regularizer_weight
  // (docs/benchmarks.md "offline_opt: regulariser").
  std::string regularizer = "torque";
  // The reading of eq. (27)'s ΔE(t) (costs/energy_objective_eq27.cpp): "deviation"
  // E(t) - E(0) or "rate" dE/dt (the motor power; README "The energy objective's form").
  std::string energy_form = "deviation";
  // Divide eq. (27) by the motion's duration sum_s t_s (README "The step time").
  bool energy_per_time = false;
  // eq. (27) times this (the objective's scale): J^-2 s^-1 for "deviation", W^-2 s^-1 for "rate"
  double energy_weight = 0.01;
  double regularizer_weight = 1e-4;
  // Margin of the centre of pressure inside the sole box, m, along and across the foot
  // (stance wrench and impulse; README deviation 1).
  double cop_margin_m = 0.0;
  // Lower bound of both knees, rad (README deviation 8); the model's range starts at 0.
  double knee_min_rad = 0.0;
  // Bound on |hip yaw| of both legs, rad; 0 = the model's range. The controller holds the
  // swing toe along the heading and plays the gait through a pitch-plane IK, so a gait
  // that twists the hips (and the torso, torso_roll_yaw_max) is not the gait it walks.
  double hip_yaw_max_rad = 0.0;
  // Bound on the stance foot's yaw moment, |m_n| <= yaw_moment_max_m * f_n (and the same
  // on the impact impulse), m; 0 = unbounded. A sole on the ground resists yaw only by
  // friction at its contact points (MuJoCo's condim-3 box: at most mu f_n times the
  // 5.2 cm corner radius, less while it also carries a horizontal force). Unbounded, the
  // 1 m/s gait asks for up to 0.045 f_n while pushing 0.26 f_n forward, and MuJoCo's
  // stance foot turns 15 deg in the open-loop replay of its step 1 (docs/benchmarks.md).
  double yaw_moment_max_m = 0.0;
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
