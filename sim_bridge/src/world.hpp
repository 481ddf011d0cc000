// The simulated world: MuJoCo model + data, the joint PD law applied each sim step, the
// terrain and mass hooks, and extraction of the sensor packet and the ground truth.
#pragma once
#include <mujoco/mujoco.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "cosmos_joint_cmd_t.h"
#include "cosmos_joints.hpp"
#include "cosmos_robot_state_t.h"
#include "cosmos_sim_ground_truth_t.h"
#include "options.hpp"

namespace simb {

struct WorldConfig {
  double slope_rad = 0;    // floor tilt about y, + = uphill along +x
  double mass_scale = 1;   // every body's mass and inertia
  std::vector<Push> pushes;
  double gyro_noise = 0, accel_noise = 0, enc_noise = 0, encvel_noise = 0;
  unsigned long long seed = 1;
};

class World {
 public:
  // Loads the MJCF and sets the world up; nullptr and *err (one line) on failure.
  static std::unique_ptr<World> create(const std::string& model_path, const WorldConfig& cfg,
                                       std::string* err);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Advances `substeps` sim steps applying the joint command's PD law at every step.
  void advance(const cosmos_joint_cmd_t& cmd, int substeps);

  // The sensor packet at the current time (with configured noise), and the ground truth.
  void read_state(long long seq, cosmos_robot_state_t* s);
  void read_ground_truth(long long seq, cosmos_sim_ground_truth_t* g) const;

  double time() const { return d_->time; }
  double timestep() const { return m_->opt.timestep; }
  double torso_height() const { return d_->qpos[2]; }
  long long vel_limit_clips() const { return vel_limit_clips_; }
  // |torque| the actuators can give, per joint (N m; the ctrlrange's larger bound).
  const double* tau_max() const { return tau_abs_; }
  // MuJoCo's warnings so far (mjData.warning[].number), total and per kind (mjtWarning).
  long long warnings(long long per_kind[mjNWARNING]) const;
  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_; }

  // The stand pose of the joints used at start-up (keyframe, ankles pitched to the slope).
  const double* stand_q() const { return stand_q_; }

 private:
  World() = default;
  bool bind(std::string* err);
  void apply_mass_scale(double s);
  void place_on_slope(double slope);
  void set_ctrl(const cosmos_joint_cmd_t& cmd);
  void set_push();
  void capture_contacts();
  int sensor(const char* name, int dim, std::string* err) const;

  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  WorldConfig cfg_;
  int qadr_[kNJ] = {}, dadr_[kNJ] = {}, act_[kNJ] = {};
  double tau_lo_[kNJ] = {}, tau_hi_[kNJ] = {}, tau_abs_[kNJ] = {};
  double qvel_max_ = 0;
  int torso_ = -1, floor_ = -1, foot_[2] = {-1, -1}, sole_site_[2] = {-1, -1};
  // sensordata addresses
  int s_quat_ = 0, s_gyro_ = 0, s_acc_ = 0, s_q_[kNJ] = {}, s_qd_[kNJ] = {}, s_tau_[kNJ] = {};
  int s_fforce_[2] = {}, s_ftorque_[2] = {}, s_angvel_ = 0, s_linvel_ = 0, s_com_ = 0,
      s_comvel_ = 0;
  double stand_q_[kNJ] = {};
  long long vel_limit_clips_ = 0;
  // Contact ground truth, captured after the last constraint solve of a period.
  double foot_force_[2][3] = {}, foot_cop_[2][3] = {}, cop_[3] = {};
  bool foot_contact_[2] = {};
  std::mt19937_64 rng_;
};

}  // namespace simb
