// Fig. 6's claim on a small problem (3 steps of 5 LGL nodes, 1 m/s, cold; the full
// 4 x 9 ablations are configs/ablations.json): (a) the criterion with the energy objective
// keeps the energy change per step regular over steps >= 1 (step 0 starts from a free
// state), (b) without the criterion, with the speed MSE objective, it is not: the spread of
// (a)'s changes is far below (b)'s. Measured figures: kSpread comment below.
#include <gtest/gtest.h>

#include <algorithm>

#include "gait_test_util.hpp"

using namespace cosmos::opt;

namespace {

double spread_after_step0(const GaitOutcome& o) {
  double lo = 1e300, hi = -1e300;
  for (size_t s = 1; s < o.solution.steps.size(); ++s) {
    const double de = o.solution.steps[s].dE_k_swing + o.solution.steps[s].dE_k_impact;
    lo = std::min(lo, de), hi = std::max(hi, de);
  }
  return hi - lo;
}

}  // namespace

TEST(AblationSmallTest, CriterionKeepsTheEnergyChangeRegularAndTheSpeedObjectiveDoesNot) {
  const std::string cfg_text = R"({
    "model": ")" + std::string(COSMOS_OPT_MODEL) + R"(",
    "sim_model": ")" + std::string(COSMOS_SIM_MODEL) + R"(",
    "max_cpu_time_s": 300,
    "formulation": {"steps": 3, "nodes_per_step": 5},
    "gaits": [
      {"name": "a", "speed_mps": 1.0, "stability_criterion": true, "objective": "energy",
       "warm_start": "none"},
      {"name": "b", "speed_mps": 1.0, "stability_criterion": false, "objective": "speed_mse",
       "warm_start": "none"}]})";
  const std::vector<GaitOutcome> out = testutil::run_config_text(cfg_text).out;
  ASSERT_EQ(out.size(), 2u);
  ASSERT_TRUE(out[0].converged) << out[0].result.status;
  ASSERT_TRUE(out[1].converged) << out[1].result.status;
  const double a = spread_after_step0(out[0]), b = spread_after_step0(out[1]);
  std::printf("energy change spread over steps 1-2: (a) %.3g J, (b) %.3g J\n", a, b);
  EXPECT_GT(b, 1.0);
  EXPECT_LT(a, 0.1 * b);
}
