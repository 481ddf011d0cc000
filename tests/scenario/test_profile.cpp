// rt_control's deterministic task input (rt_control/daemon/rtcd_profile.c).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

extern "C" {
#include "rtcd_profile.h"
}

namespace {

std::string write_file(const char* name, const std::string& text) {
  std::string path = std::string(::testing::TempDir()) + name;
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

TEST(ProfileTest, InterpolatesLinearlyAndHoldsTheEnds) {
  rtcd_profile p;
  rtcd_profile_init(&p);
  char err[256];
  std::string path = write_file("prof_ok.txt", "# t v\n0 0\n\n3, 0\n8 1.0  # ramp\n12 1\n");
  ASSERT_EQ(rtcd_profile_load(&p, path.c_str(), err, sizeof err), 0) << err;
  EXPECT_EQ(p.n, 4);
  EXPECT_DOUBLE_EQ(rtcd_profile_eval(&p, -1.0), 0.0);
  EXPECT_DOUBLE_EQ(rtcd_profile_eval(&p, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(rtcd_profile_eval(&p, 5.5), 0.5);
  EXPECT_DOUBLE_EQ(rtcd_profile_eval(&p, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(rtcd_profile_eval(&p, 100.0), 1.0);
}

TEST(ProfileTest, SwitchesStandToWalkAtTheGivenSimTimeAndSetsTheSpeedOnlyInWalk) {
  rtcd_profile p;
  rtcd_profile_init(&p);
  p.walk_at_s = 1.0;
  p.n = 2;
  p.t_s[0] = 0, p.v_mps[0] = 0.2, p.t_s[1] = 10, p.v_mps[1] = 1.2;
  rtc_request r = {RTC_MODE_STAND, 0.0, 0.0};
  rtcd_profile_apply(&p, 0.5, &r);
  EXPECT_EQ(r.mode, RTC_MODE_STAND);
  EXPECT_EQ(r.v_target, 0.0);
  rtcd_profile_apply(&p, 5.0, &r);
  EXPECT_EQ(r.mode, RTC_MODE_WALK);
  EXPECT_DOUBLE_EQ(r.v_target, 0.7);
  rtc_request e = {RTC_MODE_ESTOP, 0.0, 0.0};
  rtcd_profile_apply(&p, 5.0, &e);
  EXPECT_EQ(e.mode, RTC_MODE_ESTOP) << "an e-stop is never overridden";
  EXPECT_EQ(e.v_target, 0.0);
}

TEST(ProfileTest, RejectsBadFilesWithOneLineAndLeavesAnEmptyProfile) {
  const char* bad[] = {"0 0\nabc 1\n", "0 0\n1\n", "0 0\n2 1\n1 1\n", "0 nan\n", "# only\n",
                       "0 0 0\n"};
  for (const char* text : bad) {
    rtcd_profile p;
    rtcd_profile_init(&p);
    char err[256] = "";
    std::string path = write_file("prof_bad.txt", text);
    EXPECT_EQ(rtcd_profile_load(&p, path.c_str(), err, sizeof err), -1) << text;
    EXPECT_EQ(p.n, 0);
    EXPECT_NE(std::string(err).find("profile"), std::string::npos);
    EXPECT_EQ(std::string(err).find('\n'), std::string::npos);
  }
  std::string many;
  for (int i = 0; i <= RTCD_PROFILE_MAX; ++i) many += std::to_string(i) + " 0.1\n";
  rtcd_profile p;
  rtcd_profile_init(&p);
  char err[256];
  EXPECT_EQ(rtcd_profile_load(&p, write_file("prof_many.txt", many).c_str(), err, sizeof err), -1);
  EXPECT_NE(std::string(err).find("more than"), std::string::npos);
  EXPECT_EQ(rtcd_profile_load(&p, "/nonexistent/prof.txt", err, sizeof err), -1);
}

}  // namespace
