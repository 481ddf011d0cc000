// The committed library (offline_opt/results/library/*.json, the solutions the header is
// exported from) satisfies eq. (19), ΔE_K,sw + ΔE_K,imp <= 0, in every step: each stored
// solution is re-evaluated under library.json's formulation (analyse(): the kinetic
// energies from the state, as the criterion rows compute them), not read from a report.
// Steps >= 1 are the steady walk; step 0 starts from a free state and is checked too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config.hpp"
#include "gait_problem.hpp"
#include "robot.hpp"
#include "solution.hpp"

using namespace cosmos::opt;

TEST(LibraryCriterionTest, EveryStoredGaitSatisfiesEq19InEveryStep) {
  const std::string src = COSMOS_SRC;
  Config cfg;
  std::string err;
  ASSERT_TRUE(load_config(src + "/offline_opt/configs/library.json", &cfg, &err)) << err;
  cosmos::dyn::RobotModel m;
  RobotExtras ex;
  ASSERT_TRUE(load_robot(cfg.model, &m, &ex, &err)) << err;
  int checked = 0;
  for (const GaitSpec& g : cfg.gaits) {
    const std::string path = src + "/offline_opt/results/library/" + g.name + ".json";
    std::ifstream in(path);
    ASSERT_TRUE(in) << "missing stored solution " << path;
    nlohmann::json j;
    in >> j;
    GaitProblem gp(m, ex, g);
    Eigen::VectorXd x;
    ASSERT_TRUE(stored_x(j, gp, &x)) << g.name << ": stored solution does not fit library.json";
    const GaitSolution sol = analyse(gp, x);
    ASSERT_EQ(static_cast<int>(sol.steps.size()), gp.steps());
    for (int s = 0; s < gp.steps(); ++s) {
      const double de = sol.steps[s].dE_k_swing + sol.steps[s].dE_k_impact;
      // The rows hold it to Ipopt's feasibility tolerance (1e-7 scaled), a few 1e-6 J.
      EXPECT_LE(de, 1e-5) << g.name << " step " << s << ": energy change " << de << " J";
    }
    ++checked;
  }
  EXPECT_EQ(checked, 16);
}
