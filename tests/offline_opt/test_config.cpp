#include <gtest/gtest.h>

#include "config.hpp"

using cosmos::opt::Config;
using cosmos::opt::parse_config;

namespace {
const std::string kModel = std::string("\"model\": \"") + COSMOS_OPT_MODEL + "\"";
bool parse(const std::string& body, Config* c, std::string* err) {
  return parse_config("{" + kModel + "," + body + "}", "/", c, err);
}
}  // namespace

TEST(ConfigTest, AcceptsHermiteSimpsonPerGait) {
  Config c;
  std::string err;
  ASSERT_TRUE(parse(R"("gaits": [{"name": "a", "speed_mps": 1, "transcription": "hermite-simpson"},
      {"name": "b", "speed_mps": 1}])", &c, &err)) << err;
  EXPECT_EQ(c.gaits[0].f.transcription, "hermite-simpson");
  EXPECT_EQ(c.gaits[1].f.transcription, "lgl");
  EXPECT_EQ(c.gaits[0].f.stance_constraint, "auto");
}

TEST(ConfigTest, ParsesDefaultsAndGaitOverrides) {
  Config c;
  std::string err;
  ASSERT_TRUE(parse(R"("formulation": {"nodes_per_step": 11},
      "gaits": [{"speed_mps": 0.5}, {"speed_mps": 0.2, "slope_deg": 5, "periodicity": true}])",
                    &c, &err)) << err;
  ASSERT_EQ(c.gaits.size(), 2u);
  EXPECT_EQ(c.gaits[0].name, "level_0.50");
  EXPECT_EQ(c.gaits[1].name, "slope_0.20");
  EXPECT_EQ(c.gaits[0].f.nodes_per_step, 11);
  EXPECT_TRUE(c.gaits[1].f.periodicity);
  EXPECT_FALSE(c.gaits[0].f.periodicity);
  EXPECT_TRUE(c.gaits[0].f.cop_in_sole);
  EXPECT_DOUBLE_EQ(c.gaits[0].f.step_time_min, 0.3);
  EXPECT_DOUBLE_EQ(c.gaits[0].f.friction_mu, 0.7);
  EXPECT_EQ(c.gaits[0].f.energy_form, "deviation");
}

struct BadCase {
  const char* body;
  const char* expect;  // substring of the error line
};

class ConfigRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigRejects, WithOneClearLine) {
  Config c;
  std::string err;
  EXPECT_FALSE(parse(GetParam().body, &c, &err));
  EXPECT_NE(err.find(GetParam().expect), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), std::string::npos) << err;
}

INSTANTIATE_TEST_SUITE_P(
    Bad, ConfigRejects,
    ::testing::Values(
        BadCase{R"("gaits": [{"speed_mps": 0.5}], "colour": 3)", "unknown key 'colour'"},
        BadCase{R"("gaits": [{"speed_mps": 0.5, "sped": 1}])", "unknown key 'sped'"},
        BadCase{R"("formulation": {"torso_z_range": [0.6, 0.5]}, "gaits": [{"speed_mps": 0}])",
                "inverted bounds"},
        BadCase{R"("formulation": {"step_time_range": [-0.1, 0.5]}, "gaits": [{"speed_mps": 0}])",
                "step_time_range must be positive"},
        BadCase{R"("gaits": [{"speed_mps": -0.1}])", "out of range"},
        BadCase{R"("gaits": [{"speed_mps": 3}])", "out of range"},
        BadCase{R"("gaits": [{"speed_mps": 0.5, "slope_deg": 40}])", "slope_deg out of range"},
        BadCase{R"("gaits": [{"speed_mps": "fast"}])", "must be a number"},
        BadCase{R"("gaits": [])", "non-empty"},
        BadCase{R"("gaits": [{"speed_mps": 0.5}, {"speed_mps": 0.5}])", "not unique"},
        BadCase{R"("formulation": {"nodes_per_step": 8}, "gaits": [{"speed_mps": 0}])", "odd"},
        BadCase{R"("formulation": {"objective": "fun"}, "gaits": [{"speed_mps": 0}])", "objective"},
        BadCase{R"("formulation": {"transcription": "trapezoid"}, "gaits": [{"speed_mps": 0}])",
                "must be \"lgl\", \"lgl-q\", \"lgl-q-qdd\" or \"hermite-simpson\""},
        BadCase{R"("gaits": [{"speed_mps": 0, "warm_start_from": "/no/such.json"}])", "file not found"},
        BadCase{R"("formulation": {"stance_constraint": "velocity"}, "gaits": [{"speed_mps": 0}])",
                "stance_constraint must be"},
        BadCase{R"("mu_strategy": "fast", "gaits": [{"speed_mps": 0}])", "mu_strategy"},
        BadCase{R"("formulation": {"energy_form": "power"}, "gaits": [{"speed_mps": 0}])",
                "energy_form must be \"deviation\", \"rate\" or \"joint_power\""},
        BadCase{R"("formulation": {"start_stance_tol_m": 0}, "gaits": [{"speed_mps": 0}])",
                "start_stance_tol_m must be in (0, 1]"},
        BadCase{R"("hessian": "magic", "gaits": [{"speed_mps": 0}])", "hessian"},
        BadCase{R"("gaits": [{"speed_mps": 0, "warm_start": "level_0.50"}, {"speed_mps": 0.5}])",
                "name of an earlier gait"},
        BadCase{R"("ipopt_options": {"tol": [1]}, "gaits": [{"speed_mps": 0}])",
                "must be a string or a number"},
        BadCase{R"("gaits": [{"speed_mps": 0}], )", "not valid JSON"}));

TEST(ConfigTest, WarmStartNamesAnEarlierGaitAndIpoptOptionsKeepTheirText) {
  Config c;
  std::string err;
  ASSERT_TRUE(parse_config(R"({"model": ")" + std::string(COSMOS_OPT_MODEL) +
                               R"(", "ipopt_options": {"mumps_pivot_order": 5, "bound_push": 0.001,
                               "mu_oracle": "probing"}, "gaits": [{"speed_mps": 0},
                               {"speed_mps": 0.5, "slope_deg": 5, "warm_start": "level_0.00"}]})",
                           "/", &c, &err)) << err;
  EXPECT_EQ(c.gaits[1].warm_start, "level_0.00");
  ASSERT_EQ(c.ipopt_options.size(), 3u);
  EXPECT_EQ(c.ipopt_options[0], (std::pair<std::string, std::string>{"bound_push", "0.001"}));
  EXPECT_EQ(c.ipopt_options[1], (std::pair<std::string, std::string>{"mu_oracle", "probing"}));
  EXPECT_EQ(c.ipopt_options[2], (std::pair<std::string, std::string>{"mumps_pivot_order", "5"}));
}

TEST(ConfigTest, RejectsMissingModelFile) {
  Config c;
  std::string err;
  EXPECT_FALSE(parse_config(R"({"model": "/no/such.xml", "gaits": [{"speed_mps": 0}]})", "/", &c, &err));
  EXPECT_NE(err.find("model file not found"), std::string::npos) << err;
  EXPECT_FALSE(parse_config(R"({"gaits": [{"speed_mps": 0}]})", "/", &c, &err));
  EXPECT_NE(err.find("missing key 'model'"), std::string::npos) << err;
}
