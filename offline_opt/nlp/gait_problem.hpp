// The paper's multi-step whole-body gait NLP (sections 2-3, 5.1), built from a
// GaitSpec by build(): variable sets, constraint sets and cost terms. See
// offline_opt/README.md for the formulation and every deviation from the paper.
#pragma once

#include <cosmos/dyn/model.hpp>

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "config.hpp"
#include "nlp.hpp"
#include "transcription.hpp"

namespace cosmos::opt {

// Numbers the formulation needs beyond the rigid-body tree; all read from the model.
struct RobotExtras {
  double sole_half_length = 0;  // m, sole box half size along the foot (geom l_sole)
  double sole_half_width = 0;   // m
  double qvel_max = 0;          // rad/s, joint speed limit (custom numeric cosmos_qvel_max)
  double torque_max = 0;        // N m (custom numeric cosmos_torque_max)
  std::array<double, 3> stand{};  // nominal hip pitch, knee, ankle (cosmos_stand_sagittal)
};

// Loads the 16-coordinate model and its extras; false + *err (one line) on failure.
bool load_robot(const std::string& mjcf, dyn::RobotModel* m, RobotExtras* ex, std::string* err);

// Resolves FormulationOptions::stance_constraint: true = "acceleration" (the "auto" default
// for Hermite-Simpson), false = "position" (the default for LGL).
bool stance_at_acceleration_level(const FormulationOptions& f);

// Names of the constraint groups (reported when a solve is infeasible).
namespace names {
inline const char* const kDefectPos = "defect_position";   // LGL: sum D q = ts/2 qd; or HS
inline const char* const kDefectVel = "defect_velocity";   // LGL: sum D qd = ts/2 qdd; or HS
inline const char* const kDynamics = "dynamics";           // eq. (2): ID - Bu - J^T lam
inline const char* const kStancePin = "stance_pinned";     // eqs. (3)-(4), position level
inline const char* const kStanceVel0 = "stance_velocity0";
inline const char* const kStanceAcc = "stance_acceleration";  // J q̈ + J̇ q̇ = 0 (eq. 4)
inline const char* const kImpact = "impact_map";           // eqs. (A1)-(A2)
inline const char* const kContinuity = "position_continuity";
inline const char* const kTouchdown = "touchdown";         // eq. (11) + foot on ground
inline const char* const kStart = "initial_swing_foot";
inline const char* const kPath = "swing_and_torso_path";   // eqs. (6)-(8), (7)
inline const char* const kPlacement = "foot_placement";     // landing one step ahead
inline const char* const kWrench = "stance_wrench";        // friction + CoP
inline const char* const kImpactCone = "impact_friction";  // eq. (12)
inline const char* const kSpeed = "mean_speed";            // eq. (10)
inline const char* const kCriterion = "stability_criterion";  // eq. (19)
inline const char* const kPeriodic = "periodicity";        // ablation (c)
inline const char* const kEnergyRef = "energy_reference";  // E = energy at the first node
}  // namespace names

// Where one step's variables live in x.
struct StepIndex {
  int ts = 0;          // step time, s
  int q = 0, qd = 0;   // N x 16 each, node-major: q + 16 k + j
  int qdd = 0;         // N x 16 accelerations (auxiliary, see README)
  int u = 0;           // N x 10 joint torques, N m
  int lam = 0;         // N x 6 stance wrench at the stance sole (N, N m, world)
  int imp = 0;         // 6 impulse at the end-of-step impact (N s, N m s, world)
  int qd_plus = 0;     // 16 post-impact velocity (the next step's qd at node 0)
  bool left_stance = true;
};

class GaitProblem {
 public:
  GaitProblem(const dyn::RobotModel& m, const RobotExtras& ex, const GaitSpec& g);
  Problem& nlp() { return p_; }
  const Problem& nlp() const { return p_; }
  const GaitSpec& spec() const { return g_; }
  // The step's nodes, quadrature weights and interpolation (LGL or Hermite-Simpson).
  const Transcription& transcription() const { return tr_; }
  int steps() const { return static_cast<int>(st_.size()); }
  // Column of the energy objective's reference E (the last variable), -1 without one.
  int energy_ref() const { return energy_ref_; }
  int nodes() const { return N_; }
  const StepIndex& step(int s) const { return st_[s]; }
  const dyn::RobotModel& model() const { return m_; }
  const RobotExtras& extras() const { return ex_; }
  // Unit normal of the ground plane (uphill along +x), world.
  Eigen::Vector3d ground_normal() const;
  // Total mechanical energy used by the objective, J: kinetic + m g (height above slope).
  double energy(const Eigen::Matrix<double, 16, 1>& q, const Eigen::Matrix<double, 16, 1>& qd) const;

 private:
  void add_variables();
  void add_transcription();
  void add_defects(const std::string& name, int ts, int y, int dy, double scale);
  void add_contact();
  void add_impacts();
  void add_task_constraints();
  void add_costs();
  void initial_guess();

  const dyn::RobotModel& m_;
  RobotExtras ex_;
  GaitSpec g_;
  Transcription tr_;
  int energy_ref_ = -1;  // column of the energy objective's reference E (-1: none)
  int N_ = 0;
  std::vector<StepIndex> st_;
  Problem p_;
};

}  // namespace cosmos::opt
