// Shared by the gait derivative tests: the robot, tiny gait instances, perturbed guesses.
#pragma once

#include <random>
#include <stdexcept>

#include "gait_problem.hpp"
#include "robot.hpp"

namespace cosmos::opt::testutil {

struct Robot {
  cosmos::dyn::RobotModel m;
  RobotExtras ex;
  Robot() {
    std::string err;
    if (!load_robot(COSMOS_OPT_MODEL, &m, &ex, &err)) throw std::runtime_error(err);
  }
};
inline const Robot& robot() {
  static Robot r;
  return r;
}

// `steps` steps of 3 LGL nodes at 0.4 m/s.
inline GaitSpec tiny(int steps, const std::string& objective, bool periodic, double slope) {
  GaitSpec g;
  g.name = "tiny";
  g.speed_mps = 0.4;
  g.slope_deg = slope;
  g.f.steps = steps;
  g.f.nodes_per_step = 3;
  g.f.objective = objective;
  g.f.periodicity = periodic;
  return g;
}

// The same with Hermite-Simpson collocation at `nodes` (odd) nodes per step.
inline GaitSpec tiny_hs(int steps, int nodes, const std::string& objective, bool periodic,
                        double slope) {
  GaitSpec g = tiny(steps, objective, periodic, slope);
  g.f.nodes_per_step = nodes;
  g.f.transcription = "hermite-simpson";
  return g;
}

// The same with q̇ (and q̈) substituted from D q: transcription "lgl-q" or "lgl-q-qdd", at
// `nodes` nodes per step (the solver's problem is GaitProblem::solver_nlp()).
inline GaitSpec tiny_lglq(const std::string& kind, int steps, int nodes, const std::string& objective,
                          bool periodic, double slope) {
  GaitSpec g = tiny(steps, objective, periodic, slope);
  g.f.nodes_per_step = nodes;
  g.f.transcription = kind;
  return g;
}

// tiny(2, energy) at 5 nodes with a regulariser of `kind` (costs/regularizer.cpp) weighted
// to be the larger part of the objective.
inline GaitSpec tiny_regularized(const std::string& kind) {
  GaitSpec g = tiny(2, "energy", false, 0.0);
  g.f.nodes_per_step = 5;
  g.f.regularizer = kind;
  g.f.regularizer_weight = 0.1;
  return g;
}

// The initial guess plus uniform noise of +-amplitude variable scales.
inline Eigen::VectorXd perturbed_guess(const Problem& p, unsigned seed, double amplitude) {
  Eigen::VectorXd x(p.n());
  p.initial_guess(x.data());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  Eigen::VectorXd s(p.n());
  p.var_scale(s.data());
  for (int i = 0; i < p.n(); ++i) x(i) += amplitude * s(i) * d(rng);
  return x;
}

}  // namespace cosmos::opt::testutil
