// The paper's multi-step whole-body gait NLP (sections 2-3, 5.1), built from a GaitSpec:
// variable sets, constraint sets and cost terms (gait_problem.cpp lists them; one file per
// constraint group in constraints/, the objective in costs/). See offline_opt/README.md for
// the formulation and every deviation from the paper.
#pragma once

#include <cosmos/dyn/model.hpp>

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "gait_spec.hpp"
#include "nlp.hpp"
#include "substitution.hpp"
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
inline const char* const kMirror = "mirror_steps";         // step s+1 = mirror of step s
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
  // The NLP over every variable set, in the layout every solution, export and stored file
  // uses (q, q̇, q̈ at every node).
  Problem& nlp() { return p_; }
  const Problem& nlp() const { return p_; }
  // The NLP Ipopt solves: nlp() itself, or with "lgl-q" / "lgl-q-qdd" nlp() over fewer
  // variables, q̇ (and q̈) substituted by (2/t_s) D q ((2/t_s)^2 D^2 q).
  Problem& solver_nlp() { return reduced_ ? reduced_->problem() : p_; }
  const Problem& solver_nlp() const { return reduced_ ? reduced_->problem() : p_; }
  // The substitution between the two (nullptr when they are the same problem).
  const ReducedProblem* reduction() const { return reduced_.get(); }
  // nlp()'s x <-> solver_nlp()'s x.
  Eigen::VectorXd to_solver(const Eigen::VectorXd& x) const { return reduced_ ? reduced_->reduce(x) : x; }
  Eigen::VectorXd from_solver(const Eigen::VectorXd& x) const { return reduced_ ? reduced_->expand(x) : x; }
  // Sets the start of both problems from nlp()'s x, and both problems' thread counts.
  void set_initial_guess(const Eigen::VectorXd& x);
  void set_threads(int threads);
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
  // One function per constraint group (constraints/*.cpp, named by the paper's equation),
  // per step s where it takes one; the constructor calls them in a fixed order.
  void add_variables();                                    // variables.cpp
  void add_defect_set(const std::string& name, int ts, int y, int dy, double scale);
  void add_defects(int s);                                 // defects_eq26.cpp
  void add_substitution();                                 // defects_eq26.cpp (lgl-q)
  void add_dynamics(int s);                                // dynamics_eq2.cpp
  void add_stance(int s);                                  // stance_eq3_eq4.cpp
  void add_stance_wrench(int s);                           // stance_wrench.cpp
  void add_impact_map(int s);                              // impact_map_A1_A2.cpp
  void add_impact_friction(int s);                         // impact_friction_eq12.cpp
  void add_touchdown(int s);                               // touchdown_eq11.cpp
  void add_position_continuity(int s);                     // position_continuity_eq15.cpp
  void add_start();                                        // start_of_motion.cpp
  void add_swing_and_torso_path(int s);                    // swing_and_torso_path_eq6_eq8.cpp
  void add_foot_placement(int s);                          // foot_placement.cpp
  void add_stability_criterion(int s);                     // stability_criterion_eq19.cpp
  void add_mean_speed();                                   // mean_speed_eq10.cpp
  void add_periodicity();                                  // periodicity.cpp
  void add_mirror_steps();                                 // periodicity.cpp
  void add_energy_objective();                             // costs/energy_objective_eq27.cpp
  void add_speed_objective();                              // costs/speed_objective.cpp
  void add_regularizer();                                  // costs/regularizer.cpp
  void initial_guess();                                    // initial_guess.cpp

  const dyn::RobotModel& m_;
  RobotExtras ex_;
  GaitSpec g_;
  Transcription tr_;
  int energy_ref_ = -1;  // column of the energy objective's reference E (-1: none)
  int N_ = 0;
  std::vector<StepIndex> st_;
  Problem p_;
  std::unique_ptr<ReducedProblem> reduced_;  // after p_: it refers to p_'s sets
};

}  // namespace cosmos::opt
