// Shared by the gait derivative tests: the robot, tiny gait instances, perturbed guesses.
#pragma once

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "config.hpp"
#include "gait_problem.hpp"
#include "robot.hpp"
#include "run.hpp"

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

// tiny(2, energy) with each non-default energy_form (costs/energy_objective_eq27.cpp):
// "rate" on level ground and on a 5° slope (its CoG-velocity term), and "joint_power".
inline std::vector<GaitSpec> tiny_energy_forms() {
  std::vector<GaitSpec> v;
  for (const auto& [form, slope] : {std::pair<const char*, double>{"rate", 0.0}, {"rate", 5.0}, {"joint_power", 0.0}}) {
    GaitSpec g = tiny(2, "energy", false, slope);
    g.f.energy_form = form;
    g.name = std::string(form) + (slope != 0 ? " on the slope" : "");
    v.push_back(g);
  }
  return v;
}

// Parses a config's JSON text and solves all its gaits (run_all) with its own model.
struct ConfigRun {
  Config cfg;
  dyn::RobotModel m;
  RobotExtras ex;
  std::vector<GaitOutcome> out;
};
inline ConfigRun run_config_text(const std::string& text) {
  ConfigRun r;
  std::string err;
  if (!parse_config(text, ".", &r.cfg, &err)) throw std::runtime_error(err);
  if (!load_robot(r.cfg.model, &r.m, &r.ex, &err)) throw std::runtime_error(err);
  r.out = run_all(r.cfg, r.m, r.ex);
  return r;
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
