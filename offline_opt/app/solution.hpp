// What a solved GaitProblem means physically: per-step energies, speeds, and the
// node trajectories written to DIR/<gait>.json for the plots and the export.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config.hpp"
#include "gait_problem.hpp"
#include "ipopt_adapter.hpp"

namespace cosmos::opt {

struct StepSummary {
  double step_time_s = 0;
  double ke_start = 0, ke_end_minus = 0, ke_end_plus = 0;  // J, ½ q̇ᵀ D q̇
  double dE_k_swing = 0, dE_k_impact = 0;                 // J, eq. (19) terms
  double motor_work = 0, dE_p = 0;                        // J, eq. (17) terms
  double torso_speed = 0;                                  // m/s, mean over the step
  // Largest |J q̇| and |J q̈ + J̇ q̇| (inf-norm of the 6-vector) of the stance sole over the
  // step's nodes: m/s or rad/s, m/s^2 or rad/s^2. A pinned foot has both 0; a transcription
  // that holds it only at position level shows here how far it drifts (README).
  double stance_vel_max = 0, stance_acc_max = 0;
};

struct NodeSample {
  double t = 0;          // s from the gait start
  int step = 0;
  Eigen::Matrix<double, 16, 1> q, qd;
  Eigen::Matrix<double, 10, 1> u;
  Eigen::Matrix<double, 6, 1> lambda;
  Eigen::Vector3d com, vcom;
  Eigen::Vector3d lsole, rsole, lsole_v, rsole_v;
  double lsole_pitch = 0, rsole_pitch = 0;  // rad, rotation about +y
  double energy = 0;                         // J, objective's total energy
  double ke = 0;
};

struct GaitSolution {
  std::vector<StepSummary> steps;
  std::vector<NodeSample> nodes;  // all steps, node by node (shared boundary nodes twice)
  double total_time_s = 0;
  double achieved_speed_mps = 0;  // mean CoG speed (x) over the whole motion
  int exported_step = 0;          // the step the gait-library export takes (exported_step)
  double mirror_asymmetry_m = 0;  // mirror_asymmetry_m of that step
};

GaitSolution analyse(const GaitProblem& gp, const Eigen::VectorXd& x);

// Transcription accuracy (issue: "forward-integrate the optimised torques"): for each
// step, RK4 with step dt through the pinned-foot forward dynamics of cosmos_dyn, from the
// step's first node, torques = the transcription's interpolant. Returns per step the
// inf-norm error of q (rad or m) and of qd at the step end against the last node.
struct StepAccuracy {
  double q_err = 0, qd_err = 0;
};
std::vector<StepAccuracy> integrate_check(const GaitProblem& gp, const Eigen::VectorXd& x,
                                          double dt = 2e-4);

// The transcription's interpolants of step s at phase ph in [0, 1] (transcription.hpp):
// q and qd (LGL: Lagrange polynomial; HS: cubic Hermite on the knots, with qd resp. qdd
// as the slopes) and the torques u (LGL: Lagrange; HS: piecewise quadratic).
Eigen::Matrix<double, 16, 1> interpolate_q(const GaitProblem& gp, const Eigen::VectorXd& x, int s,
                                           double ph);
Eigen::Matrix<double, 16, 1> interpolate_qd(const GaitProblem& gp, const Eigen::VectorXd& x, int s,
                                            double ph);
Eigen::Matrix<double, 10, 1> interpolate_u(const GaitProblem& gp, const Eigen::VectorXd& x,
                                           int s, double ph);

// The left-stance step nearest the middle of the motion (steps 0, 2, ... are left): the one
// the gait-library export takes.
int exported_step(const GaitProblem& gp);

// The controller replays the exported left-stance step mirrored for right stance, which is
// only right if the solution's right-stance steps look the same in the sagittal plane.
// Returns the largest |difference| (m) between step s and the right-stance step before it,
// over CoM x and swing-sole x relative to each step's stance sole at 11 phases (0 if s < 1).
// Written to report.json ("mirror_asymmetry_m"); the export warns above kMirrorToleranceM.
double mirror_asymmetry_m(const GaitProblem& gp, const Eigen::VectorXd& x, int s);
constexpr double kMirrorToleranceM = 0.05;

// Ipopt settings of a config (Hessian, limits, tolerance, mu strategy, extra options).
SolverOptions solver_options(const Config& cfg);

// The solution vector "x" of a stored trajectory JSON for gp: true if it fits, also when
// it lacks the energy reference variable (one entry short: E is then the first node's
// energy).
bool stored_x(const nlohmann::json& j, const GaitProblem& gp, Eigen::VectorXd* x);

}  // namespace cosmos::opt
