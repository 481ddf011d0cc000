// sim_bridge as a separate process over real LCM: standing under pd_hold, lockstep
// determinism, the slope option and the real-time damping fallback.
#include <gtest/gtest.h>

#include <sched.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>

#include "cosmos_robot_state_t.h"
#include "cosmos_sim_ground_truth_t.h"
#include "proc_helpers.hpp"

using namespace simtest;

namespace {

struct RunResult {
  int rc = -1;
  std::string summary;
  std::vector<std::vector<uint8_t>> states, truths;
};

// Keeps the first message of each seq (a lockstep resend repeats the same bytes) and
// checks that repeats are byte-identical.
template <typename Decode>
std::vector<std::vector<uint8_t>> unique_by_seq(const std::vector<std::vector<uint8_t>>& in,
                                                Decode seq_of) {
  std::map<long long, std::vector<uint8_t>> by;
  for (const auto& m : in) {
    long long s = seq_of(m);
    auto it = by.find(s);
    if (it == by.end()) by[s] = m;
    else EXPECT_EQ(it->second, m) << "a resent state differs, seq " << s;
  }
  std::vector<std::vector<uint8_t>> out;
  for (auto& kv : by) out.push_back(kv.second);
  return out;
}

long long state_seq(const std::vector<uint8_t>& m) {
  cosmos_robot_state_t s;
  return cosmos_robot_state_t_decode(m.data(), 0, static_cast<int>(m.size()), &s) > 0 ? s.seq
                                                                                     : -1;
}
long long gt_seq(const std::vector<uint8_t>& m) {
  cosmos_sim_ground_truth_t g;
  return cosmos_sim_ground_truth_t_decode(m.data(), 0, static_cast<int>(m.size()), &g) > 0
             ? g.seq
             : -1;
}

RunResult run_with_pd_hold(int port, const char* tag, std::vector<std::string> sim_args,
                     std::vector<std::string> hold_args = {}) {
  const std::string url = url_for(port), pre = prefix_for(tag);
  const std::string sum = tmp_path(std::string(tag) + ".json");
  RunResult r;
  Recorder rec(url, {pre + "STATE", pre + "GROUND_TRUTH"});
  std::vector<std::string> h = {PD_HOLD_EXE, "--lcm-url", url, "--prefix", pre};
  h.insert(h.end(), hold_args.begin(), hold_args.end());
  Proc hold(h);
  std::vector<std::string> s = {SIM_BRIDGE_EXE, "--lcm-url", url, "--prefix", pre,
                                "--summary", sum, "--quiet"};
  s.insert(s.end(), sim_args.begin(), sim_args.end());
  const std::string err = tmp_path(std::string(tag) + ".err");
  Proc sim(s, "/dev/null", err);
  r.rc = sim.wait(120);
  if (r.rc != 0) r.summary = slurp(err);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // last datagrams
  r.summary += slurp(sum);
  std::remove(err.c_str());
  r.states = unique_by_seq(rec.messages(pre + "STATE"), state_seq);
  r.truths = unique_by_seq(rec.messages(pre + "GROUND_TRUTH"), gt_seq);
  std::remove(sum.c_str());
  return r;
}

cosmos_sim_ground_truth_t gt(const std::vector<uint8_t>& m) {
  cosmos_sim_ground_truth_t g;
  EXPECT_GT(cosmos_sim_ground_truth_t_decode(m.data(), 0, static_cast<int>(m.size()), &g), 0);
  return g;
}

}  // namespace

TEST(SimBridgeRun, StandsFiveSecondsUnderPdHoldWithinTwoCentimetres) {
  RunResult r = run_with_pd_hold(7711, "stand", {"--duration", "5"});
  ASSERT_EQ(r.rc, 0) << r.summary;
  EXPECT_EQ(json_number(r.summary, "steps"), 5000);
  EXPECT_EQ(json_number(r.summary, "rejected_decode"), 0);
  EXPECT_EQ(json_number(r.summary, "damping_fallbacks"), 0);
  // Every period, as the bridge saw it.
  const double z0 = json_number(r.summary, "torso_z0");
  EXPECT_NEAR(z0, 0.56605, 1e-3);
  EXPECT_LT(z0 - json_number(r.summary, "min_torso_z"), 0.02);
  EXPECT_LT(json_number(r.summary, "max_torso_z") - z0, 0.02);
  // The same from the ground truth received over UDP (which may drop a few datagrams when
  // the machine is busy: a lockstep commander gets resends, a listener does not).
  std::printf("[info] ground truth messages heard: %zu of 5001\n", r.truths.size());
  ASSERT_GT(r.truths.size(), 4500u) << "ground truth stream lost too many messages";
  double worst = 0;
  for (const auto& m : r.truths) worst = std::max(worst, std::fabs(gt(m).base_pos[2] - z0));
  EXPECT_LT(worst, 0.02) << "torso height left the 2 cm band";
  const cosmos_sim_ground_truth_t last = gt(r.truths.back());
  EXPECT_TRUE(last.foot_contact[0] && last.foot_contact[1]);
  // Both feet carry the whole weight (about 28 kg) at rest.
  EXPECT_NEAR(last.foot_force[0][2] + last.foot_force[1][2], 27.9 * 9.81, 10.0);
}

// The recorder is the lockstep commander itself, so it receives every state (a lost
// datagram is resent) and the comparison covers the whole stream.
struct Recorded {
  int rc;
  std::vector<std::vector<uint8_t>> states, truths;
};

Recorded record_lockstep(int port, const char* tag, const std::vector<std::string>& args) {
  const std::string url = url_for(port), pre = prefix_for(tag);
  Recorder gt_rec(url, {pre + "GROUND_TRUTH"});
  Commander cmd(url, pre, [](long long, const std::vector<uint8_t>&) {
    return std::vector<std::vector<uint8_t>>{};
  });
  // A long lockstep timeout: a loaded CI machine can starve the commander for a while.
  std::vector<std::string> a = {SIM_BRIDGE_EXE, "--lcm-url", url,     "--prefix",
                                pre,            "--quiet",  "--timeout-ms", "20000"};
  a.insert(a.end(), args.begin(), args.end());
  Proc sim(a);
  Recorded r{sim.wait(120), {}, {}};
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  r.states = cmd.raw_states();
  r.truths = unique_by_seq(gt_rec.messages(pre + "GROUND_TRUTH"), gt_seq);
  return r;
}

TEST(SimBridgeRun, LockstepRunsGiveByteIdenticalStateStreams) {
  const std::vector<std::string> args = {"--duration", "1", "--gyro-noise", "0.01",
                                         "--enc-noise", "0.001", "--seed", "7",
                                         "--push", "0.3,30,0,0,0.1"};
  Recorded a = record_lockstep(7712, "det", args);
  Recorded b = record_lockstep(7712, "det", args);
  ASSERT_EQ(a.rc, 0);
  ASSERT_EQ(b.rc, 0);
  ASSERT_EQ(a.states.size(), 1001u);
  ASSERT_EQ(b.states.size(), 1001u);
  EXPECT_TRUE(a.states == b.states) << "state streams differ";
  // Ground truth: every seq both listeners heard carries the same bytes.
  std::map<long long, std::vector<uint8_t>> gb;
  for (auto& m : b.truths) gb[gt_seq(m)] = m;
  size_t common = 0;
  for (auto& m : a.truths) {
    auto it = gb.find(gt_seq(m));
    if (it == gb.end()) continue;
    ++common;
    EXPECT_EQ(it->second, m) << "ground truth differs at seq " << gt_seq(m);
  }
  // The ground-truth listener is passive (no resend), so a heavily loaded machine can drop
  // some of its datagrams; the state streams above are lossless and compared in full.
  EXPECT_GT(common, 500u);
  // The comparison can fail: another noise seed gives another stream.
  std::vector<std::string> other = args;
  other[7] = "8";
  Recorded c = record_lockstep(7712, "det", other);
  ASSERT_EQ(c.rc, 0);
  EXPECT_FALSE(a.states == c.states);
  // The push shows in the ground truth during its window only.
  for (auto& m : a.truths) {
    const cosmos_sim_ground_truth_t g = gt(m);
    const bool in_window = g.sim_time > 0.3005 && g.sim_time < 0.3995;
    const bool outside = g.sim_time < 0.2995 || g.sim_time > 0.4005;
    if (in_window) EXPECT_DOUBLE_EQ(g.push_force[0], 30.0) << g.sim_time;
    if (outside) EXPECT_DOUBLE_EQ(g.push_force[0], 0.0) << g.sim_time;
  }
}

TEST(SimBridgeRun, SlopeOptionPutsFeetOnTheTiltedPlane) {
  const double slope = 5.0 * M_PI / 180.0;
  RunResult r = run_with_pd_hold(7713, "slope", {"--duration", "1", "--slope", "5"},
                                 {"--slope", "5"});
  ASSERT_EQ(r.rc, 0) << r.summary;
  // A passive listener may miss a few datagrams on a busy machine: check every one heard.
  std::printf("[info] ground truth messages heard: %zu of 1001\n", r.truths.size());
  ASSERT_GT(r.truths.size(), 900u);
  const cosmos_sim_ground_truth_t first = gt(r.truths.front()), last = gt(r.truths.back());
  EXPECT_LT(first.seq, 20);
  EXPECT_GT(last.seq, 980);
  for (const auto& m : r.truths) {
    const cosmos_sim_ground_truth_t g = gt(m);
    EXPECT_NEAR(g.slope, slope, 1e-12);
    for (int f = 0; f < 2; ++f) {
      // Sole centre on the plane z = x tan(slope), flat and loaded, all the time.
      EXPECT_NEAR(g.foot_pos[f][2], g.foot_pos[f][0] * std::tan(slope), 2e-3) << g.seq;
      if (g.seq > 20) {
        EXPECT_TRUE(g.foot_contact[f]) << g.seq;
        EXPECT_GT(g.foot_force[f][2], 100.0) << g.seq;  // about half the weight each
      }
    }
    EXPECT_NEAR(g.base_pos[2], first.base_pos[2], 0.02) << g.seq;
  }
  // Torso upright: the pose stood on the slope by pitching the ankles only.
  EXPECT_NEAR(first.base_quat[0], 1.0, 1e-9);
}

TEST(SimBridgeRun, RealtimeFallsBackToDampingWithoutCommands) {
  const std::string url = url_for(7714), pre = prefix_for("rt");
  const std::string sum = tmp_path("rt.json");
  Proc sim({SIM_BRIDGE_EXE, "--lcm-url", url, "--prefix", pre, "--realtime", "--duration",
            "0.3", "--cmd-timeout-ms", "20", "--summary", sum, "--quiet"});
  ASSERT_EQ(sim.wait(30), 0);
  const std::string js = slurp(sum);
  EXPECT_EQ(json_number(js, "steps"), 300);
  EXPECT_EQ(json_number(js, "cmd_timeouts"), 300);
  EXPECT_EQ(json_number(js, "damping_fallbacks"), 300);
  EXPECT_GT(json_number(js, "realtime_factor"), 0.0);
  std::remove(sum.c_str());
}

// The default command timeout is 20 ms: a commander that answers every state, then for
// 100 periods sends only garbled CMDs, then answers again. The last good command is held
// for 20 ms, then the safe command (damping) runs until a good one comes: about 80 counted
// timeouts (a 50 ms limit would give about 50). The garbage itself is counted, never acted
// on. Wall-clock counts need both sides on time: the commander (and LCM's receive thread,
// which inherits it) and sim_bridge run under SCHED_FIFO, as the scenario runner's real-time
// runs do; on a loaded machine under SCHED_OTHER most answers come a period late.
//
// Even under SCHED_FIFO a virtual machine whose host takes its CPUs (steal time) misses
// deadlines: a bare 1 kHz clock_nanosleep loop here missed 2-4 % of them by over a period.
// The counts below measure the bridge only when the run was on time, by its own count
// (late_wakeups at most 1 % of the periods; the bridge's own work per period is printed:
// about 0.06 ms on a quiet machine, docs/benchmarks.md "sim_bridge", and its instruction
// count is benchmarked there). A late run is tried again, up to 3 times, then the timing
// checks are skipped loudly with the counts; what does not depend on timing (the garbage
// counted, each timeout running the safe command) is checked in every run.
struct Rt20Run {
  std::string js;
  std::map<long long, cosmos_robot_state_t> st;
};

// The calling thread under SCHED_FIFO 21 (threads it starts inherit it) or back to
// SCHED_OTHER; sched_setscheduler's result.
static int set_fifo(bool on) {
  sched_param sp{};
  sp.sched_priority = on ? 21 : 0;
  return sched_setscheduler(0, on ? SCHED_FIFO : SCHED_OTHER, &sp);
}

static Rt20Run run_rt20(const std::string& url, const std::string& pre, const std::string& sum,
                        long long from, long long to) {
  Rt20Run r;
  set_fifo(true);
  Commander cmd(url, pre, [from, to](long long seq, const std::vector<uint8_t>& good) {
    std::vector<std::vector<uint8_t>> out;
    if (seq >= from && seq < to) out.push_back(std::vector<uint8_t>(good.size() - 3, 0xA5));
    return out;  // empty: the good answer
  });
  set_fifo(false);  // only the commander's threads keep it
  Proc sim({CHRT_EXE, "-f", "20", SIM_BRIDGE_EXE, "--lcm-url", url, "--prefix", pre, "--realtime",
            "--duration", "0.6", "--summary", sum, "--quiet"});
  if (sim.wait(30) != 0) return r;
  r.js = slurp(sum);
  r.st = cmd.states();
  return r;
}

TEST(SimBridgeRun, RealtimeHoldsAGoodCommandFor20msThenDamps) {
  const std::string url = url_for(7716), pre = prefix_for("rt20");
  const std::string sum = tmp_path("rt20.json");
  constexpr long long kFrom = 300, kTo = 400;  // the periods with no good command
  if (set_fifo(true) != 0)
    GTEST_SKIP() << "SCHED_FIFO not permitted (" << std::strerror(errno) << "): needs root";
  set_fifo(false);
  constexpr int kTries = 3;
  std::string late_counts;
  for (int attempt = 1; attempt <= kTries; ++attempt) {
    Rt20Run r = run_rt20(url, pre, sum, kFrom, kTo);
    ASSERT_FALSE(r.js.empty()) << "sim_bridge failed";
    const std::string& js = r.js;
    const double timeouts = json_number(js, "cmd_timeouts"), steps = json_number(js, "steps");
    const double late = json_number(js, "late_wakeups");
    const double work_ms = 1e3 * (json_number(js, "step_s") + json_number(js, "publish_s")) / steps;
    std::printf("[info] try %d: cmd_timeouts %.0f, cmds_ok %.0f, late wakeups %.0f, short windows "
                "%.0f, rejected_decode %.0f, stale %.0f, bridge work %.3f ms/period\n",
                attempt, timeouts, json_number(js, "cmds_ok"), late,
                json_number(js, "short_windows"), json_number(js, "rejected_decode"),
                json_number(js, "rejected_stale"), work_ms);
    EXPECT_EQ(json_number(js, "damping_fallbacks"), timeouts);  // each one ran the safe command
    EXPECT_GE(json_number(js, "rejected_decode"), 90);
    if (late > 0.01 * steps) {
      late_counts += (late_counts.empty() ? "" : ", ") + std::to_string(static_cast<int>(late));
      continue;
    }
    EXPECT_GE(timeouts, 70);   // held no longer than about 20 ms of the 100 silent periods
    EXPECT_LE(timeouts, 110);  // the silent window and the start-up periods, nothing else
    EXPECT_GE(json_number(js, "cmds_ok"), 450);
    // What the joints got (STATE k shows the torque of period k - 1): 10 periods into the
    // window the held PD command; near its end the safe command, zero stiffness and
    // kd = --safe-kd (2): the torque is the damping of the joint's own velocity.
    auto& st = r.st;
    ASSERT_TRUE(st.count(kFrom + 10) && st.count(kTo - 5));
    EXPECT_GT(std::fabs(st[kFrom + 10].tau[3]), 3.0);
    const cosmos_robot_state_t& d = st[kTo - 5];
    for (int j = 0; j < 10; ++j)
      EXPECT_NEAR(d.tau[j], -2.0 * d.qd[j], 0.3 + 0.2 * std::fabs(d.tau[j])) << "joint " << j;
    std::remove(sum.c_str());
    return;
  }
  std::remove(sum.c_str());
  GTEST_SKIP() << "SKIPPED LOUDLY: the machine did not run 1 kHz on time: late wakeups "
               << late_counts << " of 600 periods in " << kTries
               << " tries (the timing checks need at most 6)";
}

TEST(SimBridgeRun, LatencyOptionAppliesEachCommandThatManyPeriodsLate) {
  const std::string url = url_for(7715), pre = prefix_for("lat");
  const std::string sum = tmp_path("lat.json");
  // One damping command (zero stiffness) at seq 100 marks the tick it lands on: with 5
  // periods of latency the damping-only period is 105 -> 106, not 100 -> 101.
  Commander cmd(url, pre, [](long long seq, const std::vector<uint8_t>& good) {
    std::vector<std::vector<uint8_t>> out;
    if (seq == 100) {
      cosmos_joint_cmd_t c;
      cosmos_joint_cmd_t_decode(good.data(), 0, static_cast<int>(good.size()), &c);
      for (int j = 0; j < 10; ++j) c.kp[j] = 0, c.kd[j] = 2, c.tau_ff[j] = 0, c.qd_des[j] = 0;
      std::vector<uint8_t> b(good.size());
      cosmos_joint_cmd_t_encode(b.data(), 0, static_cast<int>(b.size()), &c);
      out.push_back(b);
    }
    return out;
  });
  Proc sim({SIM_BRIDGE_EXE, "--lcm-url", url, "--prefix", pre, "--duration", "0.5",
            "--latency-ms", "5", "--summary", sum, "--quiet"});
  ASSERT_EQ(sim.wait(60), 0);
  const std::string js = slurp(sum);
  EXPECT_EQ(json_number(js, "damping_fallbacks"), 5);  // the 5 start-up periods
  auto st = cmd.states();
  ASSERT_TRUE(st.count(101) && st.count(106));
  EXPECT_GT(std::fabs(st[101].tau[3]), 3.0);  // still the hold
  for (int j = 0; j < 10; ++j) EXPECT_LT(std::fabs(st[106].tau[j]), 1.0) << j;
  EXPECT_GT(json_number(js, "min_torso_z"), 0.5);
  std::remove(sum.c_str());
}
