// energy_form "joint_power" (costs/energy_objective_eq27.cpp) on a small cold solve (2 steps
// of 5 LGL nodes at 0.5 m/s): it converges and the energy term is at least half of the
// objective's value (issue 14 item 4; the full 4 x 9 gaits: docs/benchmarks.md "offline_opt:
// energy objective form"). Measured 2026-12-21: 44 iterations, share 73 %, 4 s CPU.
#include <gtest/gtest.h>

#include "gait_test_util.hpp"

using namespace cosmos::opt;

TEST(EnergyFormTest, JointPowerSmallSolveConvergesWithTheEnergyTermAtLeastHalf) {
  const std::string cfg_text = R"({
    "model": ")" + std::string(COSMOS_OPT_MODEL) + R"(",
    "max_cpu_time_s": 120,
    "formulation": {"steps": 2, "nodes_per_step": 5, "energy_form": "joint_power",
                    "energy_weight": 0.01},
    "gaits": [{"name": "p", "speed_mps": 0.5, "warm_start": "none"}]})";
  const testutil::ConfigRun run = testutil::run_config_text(cfg_text);
  const std::vector<GaitOutcome>& out = run.out;
  ASSERT_EQ(out.size(), 1u);
  ASSERT_TRUE(out[0].converged) << out[0].result.status;
  GaitProblem gp(run.m, run.ex, run.cfg.gaits[0]);
  const Eigen::VectorXd& x = out[0].result.x;
  double e = 0, r = 0;
  for (const auto& c : gp.nlp().cost_terms()) (c->name() == "regularizer" ? r : e) += c->value(x.data());
  std::printf("iterations %d, energy term %.4g, regulariser %.4g, share %.1f %%\n",
              out[0].result.iterations, e, r, 100 * e / (e + r));
  EXPECT_GE(e, 0.5 * (e + r));
}
