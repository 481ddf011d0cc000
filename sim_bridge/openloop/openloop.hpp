// Open-loop replay of an optimised gait in MuJoCo (issue 14 item 2): how far MuJoCo's
// robot (models/cosmos.xml, free joint, soft contact) drifts from the optimiser's
// trajectory (pinned stance foot, impact map) under the optimiser's own torques.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

namespace cosmos::openloop {

constexpr int kNq = 16;  // the paper's coordinates, eq. (1): x y z yaw pitch roll, 10 legs
constexpr int kNu = 10;

struct Node {
  double t = 0;  // s from the gait start
  std::array<double, kNq> q{}, qd{};
  std::array<double, kNu> u{};
  std::array<double, 6> lambda{};  // stance wrench at the stance sole: force, moment (world)
  std::array<double, 3> com{}, lsole{}, rsole{};  // m
  std::array<double, 3> vcom{}, lsole_v{}, rsole_v{};  // m/s
};

struct Step {
  std::vector<Node> nodes;  // LGL nodes, first and last at the step's ends
  bool left_stance = true;
  double t0() const { return nodes.front().t; }
  double t1() const { return nodes.back().t; }
};

struct Solution {
  std::string name;
  std::vector<Step> steps;
};

// Reads a trajectory JSON written by offline_opt (its "nodes" array). One-line error.
bool load_solution(const std::string& path, Solution* out, std::string* err);

// The transcription's interpolant at time t inside step s: Lagrange polynomial through the
// step's nodes (what offline_opt's interpolate_q/u do for LGL), or linear between nodes,
// or the previous node held.
enum class Interp { kLagrange, kLinear, kZoh };
struct Sample {
  std::array<double, kNq> q{}, qd{};
  std::array<double, kNu> u{};
  std::array<double, 6> lambda{};
};
Sample sample(const Step& st, double t, Interp how);

// Writes the paper's (q, qd) into a model with a free-joint torso (qpos = [p, quat, legs],
// qvel = [world linear velocity, body angular velocity, legs]) or into one with the
// optimiser's slide+hinge torso (models/cosmos_opt.xml). Joints are found by name.
class StateMap {
 public:
  // False with a one-line reason if the model lacks a joint of the paper's coordinates.
  bool init(const mjModel* m, std::string* err);
  void set(const mjModel* m, mjData* d, const std::array<double, kNq>& q,
           const std::array<double, kNq>& qd) const;
  bool free_base() const { return free_; }

 private:
  bool free_ = false;
  int base_qadr_ = 0, base_vadr_ = 0;
  std::array<int, kNq> qadr_{}, vadr_{};
};

struct Options {
  std::string sim_model, opt_model;
  int start_step = 0;
  int steps_beyond = 1;      // replay this many steps past the first one
  double print_every = 0.01;  // s
  Interp torque = Interp::kLagrange;
  // Overrides applied after loading (negative / empty: keep the model's).
  double timestep = -1;
  int integrator = -1;  // mjINT_EULER or mjINT_RK4
  int cone = -1;        // mjCONE_PYRAMIDAL or mjCONE_ELLIPTIC
  double impratio = -1;
  std::vector<double> solref, solimp;  // every geom
  double friction = -1;                // sliding friction of every geom
  double armature = -1, damping = -1;  // every leg joint
  int noslip = -1;
  double sole_scale = -1;  // sole boxes' length and width times this (CoP margin test)
  // Contact off; the optimiser's stance wrench is applied to the stance foot instead, so
  // the remaining drift is the integrator's and the model's, not the contact's.
  bool wrench = false;
};

struct Row {
  double t = 0;                  // s since the replay start
  int step = 0;                  // reference step
  double com_err = 0;            // |CoG_sim - CoG_opt|, m
  double com_dx = 0, com_dy = 0, com_dz = 0;  // its components, m
  double pitch_err = 0;          // torso pitch, rad
  double q_rms = 0;              // RMS over the 10 leg joints, rad
  double slip = 0;               // stance sole, horizontal distance from the optimiser's, m
  double sink = 0;               // stance sole z - optimiser's, m (negative: in the floor)
  double rot = 0;                // stance sole rotation angle against the optimiser's, rad
  double swing_dz = 0;           // swing sole z - optimiser's, m
  double fz_sim = 0, fz_opt = 0; // stance foot normal force, N
};

struct Result {
  double t0_com_err = 0;     // sim CoG at t=0 vs the JSON's node-0 CoG, m (mapping check)
  double t0_stance_err = 0;  // sim stance sole at t=0 vs the JSON's, m
  double t0_swing_err = 0;   // sim swing sole at t=0 vs the JSON's, m
  double t0_vcom_err = 0, t0_swing_vel_err = 0;  // the same for velocities, m/s
  double t0_stance_tilt = 0;  // stance sole's tilt from level at t=0, rad (slope gaits)
  double t_1cm = -1, t_5cm = -1;  // first time the CoG error reaches 1 / 5 cm (-1: never)
  double step_end_t = 0;          // duration of the first replayed step, s
  Row at_step_end;                // the row nearest the first step's end
  std::vector<Row> rows;          // every print_every, the step end, and the last step
  int sim_steps = 0;
};

// Runs the replay; false with a one-line reason on a bad model, step or option.
bool replay(const Solution& sol, const Options& o, Result* out, std::string* err);

}  // namespace cosmos::openloop
