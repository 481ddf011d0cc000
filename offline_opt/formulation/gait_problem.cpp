// The gait NLP assembled from its pieces, in this order (the order fixes the rows and the
// variables' columns). One file per constraint group in constraints/, named by the paper's
// equation; the objective in costs/; variables and their bounds in variables.cpp.
#include "gait_problem.hpp"

#include "terms.hpp"

namespace cosmos::opt {

GaitProblem::GaitProblem(const dyn::RobotModel& m, const RobotExtras& ex, const GaitSpec& g)
    : m_(m), ex_(ex), g_(g), tr_(make_transcription(g.f.transcription, g.f.nodes_per_step)), N_(g.f.nodes_per_step) {
  const FormulationOptions& f = g_.f;
  add_variables();                          // variables.cpp: section 3.1, Table I, eq. (9)
  for (int s = 0; s < steps(); ++s) {
    add_defects(s);                         // eq. (26) (LGL) or Hermite-Simpson
    add_dynamics(s);                        // eq. (2)
  }
  for (int s = 0; s < steps(); ++s) {
    add_stance(s);                          // eqs. (3)-(4)
    add_stance_wrench(s);                   // friction cone and CoP of the stance wrench
  }
  for (int s = 0; s < steps(); ++s) {
    add_impact_map(s);                      // eqs. (A1)-(A2)
    add_impact_friction(s);                 // eq. (12)
    add_touchdown(s);                       // eq. (11)
    if (s + 1 < steps()) add_position_continuity(s);  // eq. (15), q+ = q-
  }
  add_start();                              // the first swing sole (not in the paper)
  for (int s = 0; s < steps(); ++s) {
    add_swing_and_torso_path(s);            // eqs. (6)-(8)
    add_foot_placement(s);                  // landing one step ahead (not in the paper)
    if (f.stability_criterion) add_stability_criterion(s);  // eq. (19)
  }
  add_mean_speed();                         // eq. (10)
  if (f.periodicity) add_periodicity();     // ablation (c)
  if (f.mirror_steps) add_mirror_steps();
  if (f.objective == "energy")
    add_energy_objective();                 // eq. (27)
  else
    add_speed_objective();                  // ablation (b)
  if (f.regularizer_weight > 0) add_regularizer();
  initial_guess();                          // initial_guess.cpp
  p_.finalize();
  if (tr_.substituted > 0) add_substitution();  // q̇ (and q̈) from D q: solver_nlp()
}

void GaitProblem::set_initial_guess(const Eigen::VectorXd& x) {
  p_.set_initial_guess(x);
  if (reduced_) reduced_->problem().set_initial_guess(reduced_->reduce(x));
}

void GaitProblem::set_threads(int threads) {
  p_.set_threads(threads);
  if (reduced_) reduced_->problem().set_threads(threads);
}

bool stance_at_acceleration_level(const FormulationOptions& f) {
  if (f.stance_constraint == "auto") return f.transcription == "hermite-simpson";
  return f.stance_constraint == "acceleration";
}

Eigen::Vector3d GaitProblem::ground_normal() const { return terms::ground_of(g_.slope_deg).n; }

}  // namespace cosmos::opt
