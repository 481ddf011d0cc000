// openloop_replay (sim_bridge/openloop): the optimiser's state lands in MuJoCo's free-joint
// model exactly, the integration alone reproduces the optimiser's step, and the CLI fails
// cleanly.
#include "openloop.hpp"
#include "proc_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace ol = cosmos::openloop;

namespace {

const std::string kGait = std::string(COSMOS_SOURCE_DIR) + "/offline_opt/results/library/level_1.00.json";

ol::Options options() {
  ol::Options o;
  o.sim_model = std::string(COSMOS_MODEL_DIR) + "/cosmos.xml";
  o.opt_model = std::string(COSMOS_MODEL_DIR) + "/cosmos_opt.xml";
  o.steps_beyond = 0;
  return o;
}

int run(const std::vector<std::string>& args, std::string* err_text) {
  const std::string errf = ::testing::TempDir() + "openloop_err.txt";
  std::vector<std::string> argv{OPENLOOP_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  simtest::Proc p(argv, "/dev/null", errf);  // argv, no shell
  const int rc = p.wait(30);
  std::ifstream in(errf);
  err_text->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return rc;
}

}  // namespace

TEST(OpenLoop, Node0StateMapsExactlyIntoTheFreeJointModel) {
  ol::Solution sol;
  std::string err;
  ASSERT_TRUE(ol::load_solution(kGait, &sol, &err)) << err;
  ASSERT_GE(sol.steps.size(), 2u);
  EXPECT_TRUE(sol.steps[0].left_stance);
  EXPECT_FALSE(sol.steps[1].left_stance);
  for (int s = 0; s < 2; ++s) {
    ol::Options o = options();
    o.start_step = s;
    ol::Result r;
    ASSERT_TRUE(ol::replay(sol, o, &r, &err)) << err;
    // The JSON's CoG and soles come from cosmos_dyn; MuJoCo's from cosmos.xml.
    EXPECT_LT(r.t0_com_err, 1e-9) << "step " << s;
    EXPECT_LT(r.t0_stance_err, 1e-6) << "step " << s;
    EXPECT_LT(r.t0_swing_err, 1e-6) << "step " << s;
    EXPECT_LT(r.t0_vcom_err, 1e-9) << "step " << s;
    EXPECT_LT(r.t0_swing_vel_err, 1e-9) << "step " << s;
    ASSERT_FALSE(r.rows.empty());
    EXPECT_LT(r.rows.front().com_err, 1e-12);  // against cosmos_opt.xml in MuJoCo
  }
}

TEST(OpenLoop, WithTheOptimisersWrenchOnlyEulerDriftRemains) {
  // Contact replaced by the optimiser's stance wrench: what is left is semi-implicit
  // Euler's position lag g h t / 2 (0.8 mm over the 0.33 s step at h = 0.5 ms). A wrong
  // velocity mapping (e.g. the free joint's body-frame angular velocity) shows as cm.
  ol::Solution sol;
  std::string err;
  ASSERT_TRUE(ol::load_solution(kGait, &sol, &err)) << err;
  ol::Options o = options();
  o.wrench = true;
  ol::Result r;
  ASSERT_TRUE(ol::replay(sol, o, &r, &err)) << err;
  EXPECT_NEAR(r.step_end_t, sol.steps[0].t1() - sol.steps[0].t0(), 1e-6);
  EXPECT_LT(r.at_step_end.com_err, 1.5e-3);
  EXPECT_GT(r.at_step_end.com_err, 0.2e-3);  // Euler's lag is there: the step really ran
  EXPECT_LT(std::abs(r.at_step_end.pitch_err), 0.01);
}

TEST(OpenLoop, Lagrange_InterpolatesThroughTheNodes) {
  ol::Solution sol;
  std::string err;
  ASSERT_TRUE(ol::load_solution(kGait, &sol, &err)) << err;
  const ol::Step& st = sol.steps[0];
  for (const ol::Node& n : st.nodes) {
    const ol::Sample s = ol::sample(st, n.t, ol::Interp::kLagrange);
    for (int i = 0; i < ol::kNq; ++i) EXPECT_NEAR(s.q[i], n.q[i], 1e-9);
    for (int i = 0; i < ol::kNu; ++i) EXPECT_NEAR(s.u[i], n.u[i], 1e-7);
  }
}

TEST(OpenLoop, Cli) {
  std::string e;
  EXPECT_EQ(run({"--help"}, &e), 0);
  EXPECT_EQ(run({"/nonexistent/gait.json"}, &e), 2);
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_NE(e.find("cannot read"), std::string::npos) << e;
  const std::string notjson = ::testing::TempDir() + "openloop_bad.json";
  std::ofstream(notjson) << "{\"nodes\": 3}";
  EXPECT_EQ(run({notjson}, &e), 2);
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_EQ(run({kGait, "--step", "9"}, &e), 2);
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_EQ(run({kGait, "--cone", "round"}, &e), 2);
  EXPECT_EQ(run({kGait, "--summary"}, &e), 0) << e;
}
