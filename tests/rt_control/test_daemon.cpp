// The daemon's loops over real LCM (udpm on a private port): zero allocations after
// init over 100,000 ticks, malformed and wrong-fingerprint messages dropped and counted,
// lockstep answers each seq once.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "alloc_counter.h"

extern "C" {
#include "rtc_gaitlib.h"
#include "rtcd.h"
}

namespace {

class DaemonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rtcd_config c{url_, "RTCTEST_", 1, 1000000, RTCD_VEL_ESTIMATOR, 1, 5000, RTC_MODE_STAND, 0.0};
    char err[256];
    ASSERT_EQ(rtcd_init(&d, &c, err, sizeof err), 0) << err;
    std::memset(&st, 0, sizeof st);
    const rtc_robot_params* rp = rtc_robot();
    for (int l = 0; l < 2; ++l)
      for (int k = 0; k < 3; ++k) st.q[5 * l + 2 + k] = rp->stand_sagittal[k];
    st.imu_quat[0] = 1;
    st.ankle_force[0][2] = st.ankle_force[1][2] = -130;
    std::memset(&gt, 0, sizeof gt);
  }
  void TearDown() override { rtcd_destroy(&d); }
  void publish_state(int64_t seq) {
    st.seq = seq;
    st.utime = seq * 1000;
    int n = cosmos_robot_state_t_encode(buf, 0, sizeof buf, &st);
    lcm_publish(d.lcm, "RTCTEST_STATE", buf, n);
    gt.seq = seq;
    n = cosmos_sim_ground_truth_t_encode(buf, 0, sizeof buf, &gt);
    lcm_publish(d.lcm, "RTCTEST_GROUND_TRUTH", buf, n);
  }
  void publish_request(int mode) {
    cosmos_control_request_t r{};
    r.mode = (int8_t)mode;
    int n = cosmos_control_request_t_encode(buf, 0, sizeof buf, &r);
    lcm_publish(d.lcm, "RTCTEST_REQUEST", buf, n);
  }
  // One lockstep tick through the daemon's own loop; republishes if a datagram was lost.
  bool lockstep_tick(int64_t seq) {
    for (int attempt = 0; attempt < 5; ++attempt) {
      publish_state(seq);
      volatile sig_atomic_t stop = 0;
      if (rtcd_run_lockstep(&d, &stop, d.ticks + 1, 200) == 0) return true;
    }
    return false;
  }
  const char* url_ = "udpm://239.255.76.67:7791?ttl=0";  // rt_control tests: 7790-7799
  static rtcd d;
  cosmos_robot_state_t st;
  cosmos_sim_ground_truth_t gt;
  unsigned char buf[4096];
};
rtcd DaemonTest::d;

TEST_F(DaemonTest, LockstepLoopMakesZeroAllocationsOver100000Ticks) {
  // Warm-up after init. LCM's receive thread allocates (g_regex) the first time it sees a
  // channel name, so every channel is seen before counting starts.
  publish_request(RTC_MODE_WALK);
  for (int64_t k = 0; k < 100; ++k) ASSERT_TRUE(lockstep_tick(k));
  alloc_counter_start();
  int64_t lost = 0;
  for (int64_t k = 100; k < 100100; ++k) {
    if (k % 1000 == 0) publish_request(k % 2000 ? RTC_MODE_WALK : RTC_MODE_STAND);
    if (!lockstep_tick(k)) ++lost;
  }
  alloc_counter_stop();
  EXPECT_EQ(alloc_counter_allocs(), 0);
  EXPECT_EQ(alloc_counter_frees(), 0);
  EXPECT_EQ(lost, 0);
  EXPECT_GE(d.ticks, 100100);
  EXPECT_GT(d.rx_req, 0);
}

TEST_F(DaemonTest, RealtimeLoopMakesZeroAllocations) {
  for (int64_t k = 0; k < 10; ++k) ASSERT_TRUE(lockstep_tick(k));
  volatile sig_atomic_t stop = 0;
  d.cfg.lockstep = 0;
  rtcd_run_realtime(&d, &stop, d.ticks + 50);  // warm-up
  alloc_counter_start();
  rtcd_run_realtime(&d, &stop, d.ticks + 2000);  // 2 s at 1 kHz, going stale: damping path
  alloc_counter_stop();
  EXPECT_EQ(alloc_counter_allocs(), 0);
  EXPECT_GT(d.latency.n, 2000);
}

TEST_F(DaemonTest, LockstepAnswersEachSeqOnceAndIgnoresRepeats) {
  ASSERT_TRUE(lockstep_tick(7));
  const int64_t ticks = d.ticks;
  publish_state(7);  // the bridge re-sends while it waits
  rtcd_poll(&d, 100);
  EXPECT_EQ(d.new_state, 0);
  EXPECT_EQ(d.rx_repeats, 1);
  EXPECT_EQ(d.ticks, ticks);
  EXPECT_EQ(d.ticked_seq, 7);
}

// CONVENTIONS.md "Resend": a repeated STATE means our CMD was lost; answer it again with
// the same bytes, without ticking twice. Without this, one lost datagram stalls a run.
struct CmdSeen {
  int64_t seq = -1;
  int count = 0;
  std::vector<unsigned char> first, last;
};
static void on_cmd(const lcm_recv_buf_t* rb, const char*, void* u) {
  auto* c = static_cast<CmdSeen*>(u);
  cosmos_joint_cmd_t m;
  if (cosmos_joint_cmd_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0 || m.seq != c->seq)
    return;
  const auto* p = static_cast<const unsigned char*>(rb->data);
  c->last.assign(p, p + rb->data_size);
  if (c->count++ == 0) c->first = c->last;
}

TEST_F(DaemonTest, LockstepAnswersARepeatedSeqAgainWithTheSameCommand) {
  CmdSeen seen;
  seen.seq = 9;
  lcm_subscription_t* sub = lcm_subscribe(d.lcm, "RTCTEST_CMD", on_cmd, &seen);
  ASSERT_NE(sub, nullptr);
  ASSERT_TRUE(lockstep_tick(9));
  for (int i = 0; i < 20 && seen.count < 1; ++i) rtcd_poll(&d, 20);
  ASSERT_EQ(seen.count, 1);
  const int64_t ticks = d.ticks, resends = d.cmd_resends;
  publish_state(9);  // the bridge re-sends: it did not get our answer
  volatile sig_atomic_t stop = 0;
  EXPECT_EQ(rtcd_run_lockstep(&d, &stop, d.ticks + 1, 100), -2);  // no new seq: times out
  for (int i = 0; i < 20 && seen.count < 2; ++i) rtcd_poll(&d, 20);
  lcm_unsubscribe(d.lcm, sub);
  EXPECT_EQ(d.ticks, ticks) << "a repeat must not step the controller again";
  EXPECT_EQ(d.cmd_resends, resends + 1);
  ASSERT_EQ(seen.count, 2);
  EXPECT_EQ(seen.first, seen.last) << "the resent command must be byte-identical";
}

TEST_F(DaemonTest, MalformedAndWrongFingerprintMessagesAreDroppedAndCounted) {
  ASSERT_TRUE(lockstep_tick(1));
  int n = cosmos_robot_state_t_encode(buf, 0, sizeof buf, &st);
  lcm_publish(d.lcm, "RTCTEST_STATE", buf, n - 3);  // truncated
  buf[0] ^= 0xff;                                   // wrong fingerprint
  lcm_publish(d.lcm, "RTCTEST_STATE", buf, n);
  lcm_publish(d.lcm, "RTCTEST_REQUEST", "garbage", 7);
  for (int i = 0; i < 20 && d.rx_dropped < 3; ++i) rtcd_poll(&d, 50);
  EXPECT_EQ(d.rx_dropped, 3);
  EXPECT_EQ(d.last_seq, 1);
}

// ISO 13850: an LCM REQUEST can e-stop but never reset; the local reset (SIGUSR1 in
// rt_control) clears the latch and leaves the robot idle until a new REQUEST.
TEST_F(DaemonTest, ResetIsLocalOnlyAndNeverRestartsMotion) {
  static volatile sig_atomic_t reset = 0;
  d.cfg.local_reset = &reset;
  ASSERT_TRUE(lockstep_tick(1));
  EXPECT_EQ(d.out.mode, RTC_MODE_STAND);
  publish_request(RTC_MODE_ESTOP);
  ASSERT_TRUE(lockstep_tick(2));
  EXPECT_EQ(d.out.mode, RTC_MODE_ESTOP);
  publish_request(RTC_MODE_RESET);
  publish_request(RTC_MODE_WALK);
  ASSERT_TRUE(lockstep_tick(3));
  ASSERT_TRUE(lockstep_tick(4));
  EXPECT_EQ(d.rej_req[RTCD_RX_RESET], 1);
  EXPECT_EQ(d.out.mode, RTC_MODE_ESTOP) << "REQUEST RESET over LCM must not clear the e-stop";
  EXPECT_TRUE(d.out.faults & RTC_FAULT_ESTOP);
  reset = 1;
  for (int64_t k = 5; k < 50; ++k) ASSERT_TRUE(lockstep_tick(k));
  EXPECT_EQ(reset, 0);
  EXPECT_EQ(d.local_resets, 1);
  EXPECT_EQ(d.out.faults, 0u);
  EXPECT_EQ(d.out.mode, RTC_MODE_IDLE) << "a reset never restarts motion by itself";
  publish_request(RTC_MODE_STAND);
  ASSERT_TRUE(lockstep_tick(50));
  ASSERT_TRUE(lockstep_tick(51));
  EXPECT_EQ(d.out.mode, RTC_MODE_STAND) << "a new REQUEST moves it again";
}

// A bad sample is held; a forged seq+1 with a 45 deg tilt never e-stops the controller.
TEST_F(DaemonTest, ForgedTiltedStateIsHeldNotActedOn) {
  ASSERT_TRUE(lockstep_tick(1));
  const double saved = st.imu_quat[0];
  st.imu_quat[0] = std::cos(M_PI / 8);
  st.imu_quat[1] = std::sin(M_PI / 8);
  publish_state(2);
  for (int i = 0; i < 20 && d.rej_state[RTCD_RX_IMPLAUSIBLE] < 1; ++i) rtcd_poll(&d, 20);
  st.imu_quat[0] = saved;
  st.imu_quat[1] = 0;
  EXPECT_EQ(d.rej_state[RTCD_RX_IMPLAUSIBLE], 1);
  EXPECT_EQ(d.last_seq, 1);
  ASSERT_TRUE(lockstep_tick(2));
  EXPECT_EQ(d.out.faults, 0u);
  EXPECT_EQ(d.out.mode, RTC_MODE_STAND);
}

TEST_F(DaemonTest, TicksBeforeTheFirstStateLatchNoFault) {
  for (int i = 0; i < 20; ++i) rtcd_tick(&d, 0);
  EXPECT_EQ(d.ctl.faults, 0u);
  EXPECT_EQ(d.out.mode, RTC_MODE_IDLE);
  ASSERT_TRUE(lockstep_tick(1));
  EXPECT_EQ(d.out.mode, RTC_MODE_STAND) << "the requested mode runs once data comes";
}

TEST_F(DaemonTest, StandingStateGivesTorqueCommandsAnsweringTheSeq) {
  ASSERT_TRUE(lockstep_tick(42));
  EXPECT_EQ(d.out.mode, RTC_MODE_STAND);
  EXPECT_EQ(d.ticked_seq, 42);
  double sum = 0;
  for (double t : d.out.tau_ff) sum += std::fabs(t);
  EXPECT_GT(sum, 10.0);
}

// The counter must see allocations, including those inside liblcm: otherwise the zero
// above would prove nothing.
TEST(AllocCounterTest, SeesAllocationsInOurCodeAndInsideLcm) {
  alloc_counter_start();
  void* volatile p = std::malloc(16);
  std::free(p);
  const long ours = alloc_counter_allocs();
  lcm_t* l = lcm_create("udpm://239.255.76.67:7792?ttl=0");
  alloc_counter_stop();
  ASSERT_NE(l, nullptr);
  lcm_destroy(l);
  EXPECT_EQ(ours, 1);
  EXPECT_GT(alloc_counter_allocs(), 1);
}

TEST(HistogramTest, BinsByLog2OfMicrosecondsAndReportsPercentiles) {
  rtcd_hist h{};
  for (int i = 0; i < 99; ++i) rtcd_hist_add(&h, 1500);  // 1.5 us -> bin 1 (< 2 us)
  rtcd_hist_add(&h, 70000);                             // 70 us -> bin 7 (< 128 us)
  EXPECT_EQ(h.bins[1], 99);
  EXPECT_EQ(h.bins[7], 1);
  EXPECT_EQ(rtcd_hist_percentile(&h, 0.5), 2000);
  EXPECT_EQ(h.max_ns, 70000);
}

}  // namespace

// Real time: the tick grid follows the STATE's clock (rtcd_phase_adjust). A simulated
// sender publishes at T_k = k ms, each STATE arriving 80 us later; the controller ticks on
// its own grid, starting at every phase of the period. Within 100 ticks every phase settles
// with each tick a quarter period (+- 60 us) after its STATE's arrival, so the answer is
// computed from the current STATE and has three quarters of a period to come back.
TEST(PhaseLock, TicksSettleAQuarterPeriodAfterEachState) {
  const int64_t period = 1000000, delay = 80000;
  for (int64_t start = 0; start < period; start += 50000) {
    int64_t tick = start, last_tick_seen = -1;
    int64_t age = 0;
    for (int i = 0; i < 100; ++i) {
      // The newest STATE that has arrived by this tick, and whether it is new to us.
      const int64_t k = (tick - delay) >= 0 ? (tick - delay) / period : -1;
      const bool fresh = k >= 0 && k != last_tick_seen;
      age = tick - (k * period + delay);
      if (k >= 0) last_tick_seen = k;
      tick += period + rtcd_phase_adjust(fresh, age, period);
    }
    EXPECT_NEAR(age, period / 4, 60000) << "start phase " << start / 1000 << " us";
  }
}

TEST(PhaseLock, EachMoveIsBounded) {
  const int64_t period = 1000000;
  for (int64_t age = -3 * period; age < 3 * period; age += 12345) {
    const int64_t adj = rtcd_phase_adjust(1, age, period);
    EXPECT_LE(std::llabs(adj), period / 20) << age;
  }
  EXPECT_GT(rtcd_phase_adjust(0, 0, period), 0);  // no new STATE yet: a little later
}
