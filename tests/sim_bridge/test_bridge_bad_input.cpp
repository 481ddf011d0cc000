// Bad input at sim_bridge's boundaries: model files, options, and malformed, wrong-
// fingerprint, short, non-finite and stale commands on the wire, and the lockstep timeout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cosmos_joint_cmd_t.h"
#include "cosmos_robot_state_t.h"
#include "cosmos_sim_status_t.h"
#include "proc_helpers.hpp"

using namespace simtest;

namespace {

struct Outcome {
  int rc;
  std::string err;
};

Outcome run_sim(const std::vector<std::string>& extra, double timeout_s = 30) {
  static int n = 0;
  const std::string err = tmp_path("bad" + std::to_string(n++) + ".err");
  std::vector<std::string> a = {SIM_BRIDGE_EXE, "--quiet"};
  a.insert(a.end(), extra.begin(), extra.end());
  Proc p(a, "/dev/null", err);
  Outcome o{p.wait(timeout_s), slurp(err)};
  std::remove(err.c_str());
  return o;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

std::vector<uint8_t> encode(const cosmos_joint_cmd_t& c) {
  std::vector<uint8_t> b(cosmos_joint_cmd_t_encoded_size(&c));
  cosmos_joint_cmd_t_encode(b.data(), 0, static_cast<int>(b.size()), &c);
  return b;
}

cosmos_joint_cmd_t decode(const std::vector<uint8_t>& b) {
  cosmos_joint_cmd_t c;
  cosmos_joint_cmd_t_decode(b.data(), 0, static_cast<int>(b.size()), &c);
  return c;
}

}  // namespace

TEST(SimBridgeBadInput, MissingModelGivesOneLineAndNonZeroExit) {
  Outcome o = run_sim({"--model", "/nonexistent/cosmos.xml"});
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("cannot load model"), std::string::npos) << o.err;
}

TEST(SimBridgeBadInput, BrokenModelFileGivesOneLineAndNonZeroExit) {
  const std::string f = tmp_path("broken.xml");
  { std::ofstream(f) << "<mujoco><worldbody><body name=\"a\"><geom type=\"sphere\""; }
  Outcome o = run_sim({"--model", f});
  std::remove(f.c_str());
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("cannot load model"), std::string::npos) << o.err;
}

TEST(SimBridgeBadInput, ModelWithoutCosmosJointsIsRejected) {
  const std::string f = tmp_path("other.xml");
  { std::ofstream(f) << "<mujoco><worldbody><body><freejoint/><geom size=\"0.1\"/></body>"
                        "</worldbody></mujoco>"; }
  Outcome o = run_sim({"--model", f});
  std::remove(f.c_str());
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("l_hip_roll"), std::string::npos) << o.err;
}

TEST(SimBridgeBadInput, BadLcmUrlGivesOneLineFromBridgeAndCommander) {
  Outcome o = run_sim({"--lcm-url", "bogus://nowhere"});
  EXPECT_EQ(o.rc, 2);
  EXPECT_EQ(lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("cannot open LCM"), std::string::npos) << o.err;
  const std::string err = tmp_path("hold_url.err");
  Proc hold({PD_HOLD_EXE, "--lcm-url", "udpm://999.1.1.1:7667"}, "/dev/null", err);
  EXPECT_EQ(hold.wait(10), 2);
  const std::string e = slurp(err);
  EXPECT_EQ(lines(e), 1) << e;
  std::remove(err.c_str());
}

TEST(SimBridgeBadInput, BadOptionValuesGiveOneLineAndExit2) {
  for (auto args : std::vector<std::vector<std::string>>{{"--rate", "abc"},
                                                         {"--push", "1,2,3"},
                                                         {"--push", "inf,0,0,0,1"},
                                                         {"--push", "1,nan,0,0,1"},
                                                         {"--push", "1,1e300,0,0,1"},
                                                         {"--push", "1,0,0,0,inf"},
                                                         {"--safe-kd", "1e308"},
                                                         {"--prefix", std::string(33, 'P')},
                                                         {"--duration", "1e300"},
                                                         {"--gyro-noise", "1e300"},
                                                         {"--slope", "nan"},
                                                         {"--bogus"}}) {
    Outcome o = run_sim(args);
    EXPECT_EQ(o.rc, 2) << args[0] << " " << (args.size() > 1 ? args[1] : "");
    EXPECT_EQ(lines(o.err), 1) << o.err;
  }
}

TEST(SimBridgeBadInput, LockstepTimeoutEndsTheRunWithAClearError) {
  const std::string sum = tmp_path("timeout.json");
  Outcome o = run_sim({"--lcm-url", url_for(7721), "--prefix", prefix_for("to"),
                       "--timeout-ms", "300", "--summary", sum}, 20);
  EXPECT_EQ(o.rc, 3);
  EXPECT_NE(o.err.find("lockstep timeout"), std::string::npos) << o.err;
  const std::string js = slurp(sum);
  EXPECT_EQ(json_number(js, "steps"), 0);
  EXPECT_NE(js.find("lockstep timeout"), std::string::npos);
  EXPECT_GT(json_number(js, "state_resends"), 5);  // it kept offering seq 0
  std::remove(sum.c_str());
}

// A bad command never changes what the robot does: it is dropped and counted, and the
// tick waits for a good one (the lockstep resend brings it); no damping tick.
TEST(SimBridgeBadInput, RejectsEveryBadCommandCountsItAndKeepsTheGoodOne) {
  const std::string url = url_for(7722), pre = prefix_for("rej");
  const std::string sum = tmp_path("rej.json");
  Commander cmd(url, pre, [](long long seq, const std::vector<uint8_t>& good)
                              -> std::vector<std::vector<uint8_t>> {
    std::vector<uint8_t> b = good;
    switch (seq) {
      case 100: b[0] ^= 0x5a; return {b};                   // wrong fingerprint
      case 200: b.resize(10); return {b};                   // short
      case 300: for (auto& x : b) x = static_cast<uint8_t>(x * 31 + 7); return {b};  // garbage
      case 400: b.push_back(0); return {b};                 // too long
      case 500: { auto c = decode(good); c.kp[3] = NAN; return {encode(c)}; }
      case 600: { auto c = decode(good); c.tau_ff[0] = INFINITY; return {encode(c)}; }
      case 700: { auto c = decode(good); c.qd_des[9] = -INFINITY; return {encode(c)}; }
      case 800: { auto c = decode(good); c.seq = 799; return {encode(c), good}; }  // stale first
      case 900: { auto c = decode(good); c.tau_ff[2] = 1e12; return {encode(c)}; }
      case 950: { auto c = decode(good); c.kp[0] = -1; return {encode(c)}; }
      case 960: { auto c = decode(good); c.utime = 1LL << 50; return {encode(c)}; }  // ahead
      default: return {};
    }
  });
  Recorder status_rec(url, {pre + "SIM_STATUS"});
  Outcome o = run_sim({"--lcm-url", url, "--prefix", pre, "--duration", "1", "--summary",
                       sum, "--safe-kd", "2"});
  ASSERT_EQ(o.rc, 0) << o.err;
  const std::string js = slurp(sum);
  // SIM_STATUS (10 Hz and at exit) reports the same counters as the summary.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  cosmos_sim_status_t last;
  std::memset(&last, 0, sizeof last);
  for (const auto& m : status_rec.messages(pre + "SIM_STATUS")) {
    cosmos_sim_status_t st;
    ASSERT_GT(cosmos_sim_status_t_decode(m.data(), 0, static_cast<int>(m.size()), &st), 0);
    if (st.steps >= last.steps) last = st;
  }
  EXPECT_EQ(last.steps, 1000);
  EXPECT_EQ(last.rejected_decode, 4);
  EXPECT_EQ(last.rejected_nonfinite, 3);
  EXPECT_EQ(last.rejected_implausible, 2);
  EXPECT_EQ(last.damping_fallbacks, 0);
  EXPECT_EQ(static_cast<double>(last.rejected_stale), json_number(js, "rejected_stale"));
  EXPECT_EQ(json_number(js, "steps"), 1000);
  EXPECT_EQ(json_number(js, "rejected_decode"), 4);
  EXPECT_EQ(json_number(js, "rejected_nonfinite"), 3);
  EXPECT_GE(json_number(js, "rejected_stale"), 1);
  EXPECT_EQ(json_number(js, "rejected_implausible"), 2);
  EXPECT_EQ(json_number(js, "rejected_time"), 1);
  EXPECT_EQ(json_number(js, "damping_fallbacks"), 0);
  EXPECT_EQ(json_number(js, "cmds_ok"), 1000);
  // The tick after a rejection still ran the hold (several N m at the knees), and the
  // robot is still standing, every value finite.
  auto states = cmd.states();
  ASSERT_TRUE(states.count(501) && states.count(901) && states.count(999));
  EXPECT_GT(std::fabs(states[501].tau[3]), 3.0);
  EXPECT_GT(std::fabs(states[901].tau[3]), 3.0);
  for (int j = 0; j < 10; ++j) EXPECT_TRUE(std::isfinite(states[999].q[j]));
  EXPECT_GT(json_number(js, "min_torso_z"), 0.5);
  std::remove(sum.c_str());
}

TEST(SimBridgeBadInput, PdHoldRejectsBadOptionsAndModelsWithOneLine) {
  for (auto args : std::vector<std::vector<std::string>>{{"--kp", "x"},
                                                         {"--kd", "-1"},
                                                         {"--slope", "90"},
                                                         {"--model", "/nonexistent.xml"},
                                                         {"--bogus"}}) {
    const std::string err = tmp_path("hold.err");
    std::vector<std::string> a = {PD_HOLD_EXE};
    a.insert(a.end(), args.begin(), args.end());
    Proc p(a, "/dev/null", err);
    // A bad command line exits 2 (usage); a model that does not load, 1.
    EXPECT_EQ(p.wait(10), args[0] == "--model" ? 1 : 2) << args[0];
    const std::string e = slurp(err);
    EXPECT_EQ(lines(e), 1) << e;
    EXPECT_EQ(e.rfind("pd_hold: ", 0), 0u) << e;
    std::remove(err.c_str());
  }
}

TEST(SimBridgeBadInput, PdHoldExitsOnItsOwnAfterTheBridgeIsGone) {
  const std::string url = url_for(7723), pre = prefix_for("idle");
  Proc hold({PD_HOLD_EXE, "--lcm-url", url, "--prefix", pre, "--idle-exit-ms", "300"});
  Outcome o = run_sim({"--lcm-url", url, "--prefix", pre, "--duration", "0.2"});
  ASSERT_EQ(o.rc, 0) << o.err;
  EXPECT_EQ(hold.wait(10), 0);  // idle for 300 ms after the last state, then a clean exit
}
