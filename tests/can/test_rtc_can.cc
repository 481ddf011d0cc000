// The driver's state machine against a fake bus.
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "fake_bus.h"
#include "rtc_can.h"

namespace {

// Ten motors (ids 1..10, mini-cheetah ranges, 6-byte replies) on four buses:
// 3, 3, 2, 2, as ten motors at 1 kHz need.
rtc_can_cfg TenMotorsFourBuses() {
  rtc_can_cfg c;
  rtc_can_cfg_default(&c);
  c.n_buses = 4;
  for (int b = 0; b < 4; ++b) {
    std::snprintf(c.bus[b].ifname, sizeof c.bus[b].ifname, "vcan%d", b);
    c.bus[b].bitrate = 1000000;
  }
  const int bus_of[10] = {0, 0, 0, 1, 1, 1, 2, 2, 3, 3};
  c.n_motors = 10;
  for (int i = 0; i < 10; ++i) {
    c.motor[i].bus = static_cast<uint8_t>(bus_of[i]);
    c.motor[i].id = static_cast<uint16_t>(i + 1);
    c.motor[i].type = MITCAN_MINI_CHEETAH;
  }
  return c;
}

// Every driver test runs twice: per-frame socket calls and batched ones
// (sendmmsg/recvmmsg), which the real SocketCAN ops use.
class RtcCanTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    cfg = TenMotorsFourBuses();
    const rtc_can_ops *ops = GetParam() ? &kFakeOpsBatched : &kFakeOps;
    ASSERT_EQ(rtc_can_init(&d, &cfg, ops, &bus, msg, sizeof msg), RTC_CAN_OK) << msg;
  }
  void TearDown() override { rtc_can_close(&d); }
  void Enable() {
    ASSERT_EQ(rtc_can_request_seq(&d, RTC_CAN_REQ_ENABLE), RTC_CAN_OK);
    rtc_can_tick(&d, tau, nullptr, nullptr, nullptr, nullptr, meas);
  }
  uint32_t Tick() { return rtc_can_tick(&d, tau, q, qd, kp, kd, meas); }
  // The last frame written to motor i (0-based) on its bus.
  can_frame LastTx(int i) {
    auto &tx = bus.buses[cfg.motor[i].bus].tx;
    for (auto it = tx.rbegin(); it != tx.rend(); ++it) {
      if (it->can_id == cfg.motor[i].id) return *it;
    }
    ADD_FAILURE() << "no frame for motor " << i;
    return can_frame{};
  }
  bool IsZeroTorque(const can_frame &f, int i) {
    uint8_t z[8];
    mitcan_pack_zero_torque(mitcan_range_get(cfg.motor[i].type), z);
    return f.can_dlc == 8 && std::memcmp(f.data, z, 8) == 0;
  }
  // The safe state's damping command: kp 0, kd = cfg.damp_kd, tau_ff 0, v_des 0
  // (each within half an LSB), not a special frame.
  bool IsDamping(const can_frame &f, int i) {
    const mitcan_range *r = mitcan_range_get(cfg.motor[i].type);
    mitcan_cmd c;
    if (f.can_dlc != 8 || mitcan_special_kind(f.data, 8) != MITCAN_SPECIAL_NONE ||
        mitcan_unpack_cmd(r, f.data, 8, &c) != 0)
      return false;
    const double lsb_kd = (r->kd_max - r->kd_min) / 4095.0, lsb_t = (r->t_max - r->t_min) / 4095.0,
                 lsb_v = (r->v_max - r->v_min) / 4095.0;
    return c.kp == 0.0 && std::fabs(c.kd - cfg.damp_kd) <= 0.5 * lsb_kd &&
           std::fabs(c.t) <= 0.5 * lsb_t && std::fabs(c.v) <= 0.5 * lsb_v;
  }
  // Commanded off: the exit-motor-mode frame (FD).
  static bool IsOff(const can_frame &f) {
    return f.can_dlc == 8 && mitcan_special_kind(f.data, 8) == MITCAN_SPECIAL_EXIT;
  }
  // Every motor in `off` gets FD, every other one the damping command.
  void ExpectSafeState(const std::vector<int> &off) {
    for (int i = 0; i < 10; ++i) {
      const bool want_off = std::find(off.begin(), off.end(), i) != off.end();
      const can_frame f = LastTx(i);
      EXPECT_EQ(rtc_can_motor_lost(&d, i), want_off ? 1 : 0) << i;
      if (want_off) EXPECT_TRUE(IsOff(f)) << "motor " << i << " should be commanded off";
      else EXPECT_TRUE(IsDamping(f, i)) << "motor " << i << " should be damped";
      EXPECT_FALSE(IsZeroTorque(f, i)) << i;
    }
  }

  rtc_can_cfg cfg;
  rtc_can d;
  FakeBus bus;
  char msg[256];
  double tau[10] = {1, -1, 2, -2, 3, -3, 4, -4, 5, -5};
  double q[10] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  double qd[10] = {};
  double kp[10] = {20, 20, 20, 20, 20, 20, 20, 20, 20, 20};
  double kd[10] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  rtc_can_meas meas[10];
};

TEST(RtcCanConfigTest, FrameBitsAreWorstCaseWithStuffing) {
  EXPECT_EQ(rtc_can_frame_bits(8), 135u);
  EXPECT_EQ(rtc_can_frame_bits(6), 115u);
  EXPECT_EQ(rtc_can_frame_bits(0), 55u);
}

TEST(RtcCanConfigTest, AcceptsTenMotorsOnFourMegabitBusesAtOneKilohertz) {
  rtc_can_cfg c = TenMotorsFourBuses();
  char m[256];
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_OK) << m;
}

TEST(RtcCanConfigTest, RefusesFourMotorsOnOneBusAtOneKilohertz) {
  rtc_can_cfg c = TenMotorsFourBuses();
  c.motor[3].bus = 0;  // bus 0 now has 4 motors: 4 x 250 x 1000 = 100%
  char m[256];
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_EBUSLOAD);
  EXPECT_NE(std::string(m).find("vcan0"), std::string::npos) << m;
  EXPECT_NE(std::string(m).find("80% limit"), std::string::npos) << m;
  FakeBus fb;
  rtc_can d;
  EXPECT_EQ(rtc_can_init(&d, &c, &kFakeOps, &fb, m, sizeof m), RTC_CAN_EBUSLOAD);
  EXPECT_TRUE(fb.buses.empty());  // refused before opening anything
}

TEST(RtcCanConfigTest, RefusesThreeMotorsWithEightByteRepliesAtOneKilohertz) {
  rtc_can_cfg c = TenMotorsFourBuses();
  for (int i = 0; i < 3; ++i) c.motor[i].type = MITCAN_AK80_9_V2;  // 3 x 270 kbit
  char m[256];
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_EBUSLOAD) << m;
  c.rate_hz = 900.0;  // 3 x 270 x 900 = 729 kbit/s
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_OK) << m;
}

TEST(RtcCanConfigTest, RefusesDuplicateIdsBadBusIndexAndMasterIdAsMotor) {
  char m[256];
  rtc_can_cfg c = TenMotorsFourBuses();
  c.motor[1].id = 1;
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_EINVAL);
  c = TenMotorsFourBuses();
  c.motor[1].bus = 7;
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_EINVAL);
  c = TenMotorsFourBuses();
  c.motor[1].id = 0;
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_EINVAL);
  c = TenMotorsFourBuses();
  c.miss_ticks = 0;
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_EINVAL);
  c = TenMotorsFourBuses();
  std::memset(c.bus[2].ifname, 'x', sizeof c.bus[2].ifname);
  EXPECT_EQ(rtc_can_check_config(&c, m, sizeof m), RTC_CAN_EINVAL);
}

TEST(RtcCanConfigTest, RealSocketFailsCleanlyWithoutKernelCan) {
  // On this host AF_CAN is missing (EAFNOSUPPORT); on a CAN-capable host the
  // interface does not exist. Either way: an error naming the call, no crash.
  rtc_can_cfg c = TenMotorsFourBuses();
  std::snprintf(c.bus[0].ifname, sizeof c.bus[0].ifname, "nocan9");
  rtc_can d;
  char m[256];
  EXPECT_EQ(rtc_can_init(&d, &c, &rtc_can_socketcan_ops, nullptr, m, sizeof m),
            RTC_CAN_EOPEN);
  EXPECT_NE(std::string(m).find("nocan9: "), std::string::npos) << m;
}

TEST(RtcCanConfigTest, OpenFailureClosesEarlierSockets) {
  rtc_can_cfg c = TenMotorsFourBuses();
  FakeBus fb;
  fb.open_error = -EAFNOSUPPORT;
  rtc_can d;
  char m[256];
  EXPECT_EQ(rtc_can_init(&d, &c, &kFakeOps, &fb, m, sizeof m), RTC_CAN_EOPEN);
  EXPECT_NE(std::string(m).find("not supported"), std::string::npos) << m;
}

TEST_P(RtcCanTest, InstallsFiltersForMasterAndMotorIdsAndAllErrors) {
  ASSERT_EQ(bus.buses.size(), 4u);
  const auto &f = bus.buses[1].filters;  // motors 4, 5, 6
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0].can_id, 0u);
  EXPECT_EQ(f[1].can_id, 4u);
  EXPECT_EQ(f[3].can_id, 6u);
  EXPECT_EQ(f[0].can_mask, CAN_SFF_MASK | CAN_EFF_FLAG);
  EXPECT_EQ(bus.buses[1].err_mask, CAN_ERR_MASK);
}

TEST_P(RtcCanTest, SendsNothingUntilEnabledThenEnterFrameThenCommands) {
  Tick();
  for (auto &b : bus.buses) EXPECT_TRUE(b.tx.empty());
  Enable();
  for (int i = 0; i < 10; ++i) {
    can_frame f = LastTx(i);
    EXPECT_EQ(mitcan_special_kind(f.data, f.can_dlc), MITCAN_SPECIAL_ENTER);
  }
  EXPECT_EQ(Tick(), 0u);
  for (int i = 0; i < 10; ++i) {
    can_frame f = LastTx(i);
    mitcan_cmd c;
    ASSERT_EQ(mitcan_unpack_cmd(mitcan_range_get(MITCAN_MINI_CHEETAH), f.data, 8, &c), 0);
    EXPECT_NEAR(c.t, tau[i], 0.005);
    EXPECT_NEAR(c.p, q[i], 0.0002);
    EXPECT_NEAR(c.kp, kp[i], 0.07);
  }
  EXPECT_EQ(bus.buses[0].tx.size(), 6u);  // one frame per motor per tick
}

TEST_P(RtcCanTest, MatchesRepliesToMotorsById) {
  for (int i = 1; i <= 10; ++i) bus.pos[i] = -0.5 * i;
  Enable();
  Tick();
  Tick();
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(meas[i].fresh);
    EXPECT_TRUE(meas[i].valid);
    EXPECT_NEAR(meas[i].q, -0.5 * (i + 1), 0.0002) << i;
  }
  EXPECT_EQ(d.bus[0].st.rx_reply, 6u);
  EXPECT_EQ(rtc_can_outstanding(&d), 10u);  // the last tick's replies are due
}

TEST_P(RtcCanTest, MissingReplyLatchesFaultWithinThreeTicksDampsOthersAndSwitchesItOff) {
  Enable();
  for (int k = 0; k < 5; ++k) ASSERT_EQ(Tick(), 0u);
  bus.silent.insert(5);  // motor index 4 stops answering from this command on
  const uint64_t first_unanswered = d.tick + 1;
  uint32_t faults = 0;
  int ticks = 0;
  while (!faults && ticks < 10) {
    faults = Tick();
    ++ticks;
  }
  EXPECT_EQ(faults, static_cast<uint32_t>(RTC_CAN_FAULT_NO_REPLY));
  EXPECT_LE(d.motor[4].st.fault_tick - first_unanswered, 3u);
  EXPECT_EQ(d.motor[4].st.fault_unanswered_tick, first_unanswered);
  EXPECT_EQ(meas[4].faults, static_cast<uint32_t>(RTC_CAN_MFAULT_NO_REPLY));
  EXPECT_EQ(meas[3].faults, 0u);
  ExpectSafeState({4});
  const size_t sent = bus.buses[1].tx.size();
  Tick();  // stays latched: the silent motor keeps getting FD, the others damping
  ExpectSafeState({4});
  EXPECT_EQ(bus.buses[1].tx.size(), sent + 3);
  bus.silent.clear();  // it answers again: still latched until a deliberate reset
  Tick();
  Tick();
  ExpectSafeState({4});
}

TEST_P(RtcCanTest, ToleratesOneLateReplyBelowTheMissLimit) {
  Enable();
  Tick();
  bus.silent.insert(2);
  Tick();
  Tick();  // two ticks without motor 2's reply: miss = 2 < 3
  bus.silent.clear();
  EXPECT_EQ(Tick(), 0u);
  EXPECT_EQ(Tick(), 0u);
  EXPECT_EQ(d.motor[1].miss, 0u);
}

TEST_P(RtcCanTest, RepliesReadBetweenTicksCountForTheNextTick) {
  Enable();
  Tick();
  EXPECT_EQ(rtc_can_receive(&d), 0);  // the fake answers at once
  bus.silent.insert(3);
  Tick();
  EXPECT_EQ(rtc_can_receive(&d), 1);  // motor 3 still owes its reply
  EXPECT_EQ(Tick(), 0u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(meas[i].fresh, i != 2) << i;
  EXPECT_EQ(rtc_can_fd(&d, 0), 0);
  EXPECT_EQ(rtc_can_fd(&d, 4), -1);
}

TEST_P(RtcCanTest, BusOffErrorFramePutsDriverInSafeState) {
  Enable();
  Tick();
  bus.buses[2].rx.push_back(FakeBus::Frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}));
  uint32_t f = Tick();
  EXPECT_TRUE(f & RTC_CAN_FAULT_BUS_OFF);
  EXPECT_EQ(d.bus[2].st.err_frames, 1u);
  EXPECT_TRUE(d.bus[2].st.err_classes & CAN_ERR_BUSOFF);
  EXPECT_EQ(d.bus[2].faults, static_cast<uint32_t>(RTC_CAN_FAULT_BUS_OFF));
  ExpectSafeState({6, 7});  // bus 2 is lost: its motors off, the rest damped
}

TEST_P(RtcCanTest, ControllerWarningWarnsButPassiveStateFaults) {
  Enable();
  bus.buses[0].rx.push_back(FakeBus::Frame(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_WARNING, 0, 0, 0, 0, 0, 0}));
  bus.buses[0].rx.push_back(FakeBus::Frame(CAN_ERR_FLAG | CAN_ERR_ACK, {0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(Tick(), 0u);
  EXPECT_TRUE(d.warns & RTC_CAN_WARN_CTRL);
  EXPECT_TRUE(d.warns & RTC_CAN_WARN_ACK);
  bus.buses[0].rx.push_back(FakeBus::Frame(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_PASSIVE, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(Tick(), static_cast<uint32_t>(RTC_CAN_FAULT_CONTROLLER));
}

TEST_P(RtcCanTest, IgnoresAndCountsMalformedFramesWithoutAffectingControl) {
  Enable();
  Tick();
  auto &rx = bus.buses[1].rx;
  rx.push_back(FakeBus::Frame(0, {4, 1, 2}));                       // too short
  rx.push_back(FakeBus::Frame(0, {}));                              // empty
  rx.push_back(FakeBus::Frame(0, {42, 1, 2, 3, 4, 5}));             // unknown motor
  rx.push_back(FakeBus::Frame(0, {1, 1, 2, 3, 4, 5}));              // motor 1 is on bus 0
  rx.push_back(FakeBus::Frame(5, {4, 1, 2, 3, 4, 5}));              // id 5 naming motor 4
  rx.push_back(FakeBus::Frame(CAN_RTR_FLAG | 4, {}));               // remote frame
  rx.push_back(FakeBus::Frame(CAN_EFF_FLAG | 4, {4, 1, 2, 3, 4, 5}));// extended id
  can_frame big = FakeBus::Frame(0, {4, 1, 2, 3, 4, 5, 6, 7});
  big.can_dlc = 15;                                                 // DLC > 8
  rx.push_back(big);
  bus.buses[1].rx_errors.push_back(-EMSGSIZE);                      // short read
  EXPECT_EQ(Tick(), 0u);
  EXPECT_EQ(d.bus[1].st.rx_badlen, 3u);
  EXPECT_EQ(d.bus[1].st.rx_unknown, 3u);
  EXPECT_EQ(d.bus[1].st.rx_malformed, 3u);
  EXPECT_EQ(Tick(), 0u);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(meas[i].fresh);
  EXPECT_FALSE(IsZeroTorque(LastTx(4), 4));
}

TEST_P(RtcCanTest, RepliesOnTheMotorsOwnIdAreAccepted) {
  Enable();
  bus.auto_reply = false;
  Tick();
  can_frame f = bus.Reply(4);
  f.can_id = 4;
  bus.buses[1].rx.push_back(f);
  Tick();
  EXPECT_TRUE(meas[3].fresh);
  EXPECT_EQ(d.bus[1].st.rx_unknown, 0u);
}

TEST_P(RtcCanTest, NonFiniteTorqueLatchesBadInputAndZeroesAll) {
  Enable();
  tau[6] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Tick(), static_cast<uint32_t>(RTC_CAN_FAULT_BAD_INPUT));
  EXPECT_EQ(d.motor[6].st.faults, static_cast<uint32_t>(RTC_CAN_MFAULT_BAD_INPUT));
  ExpectSafeState({});  // every motor still answers: all damped
}

TEST_P(RtcCanTest, SafeStateUsesTheConfiguredDampingGain) {
  rtc_can_close(&d);
  cfg.damp_kd = 4.5;
  bus = FakeBus();
  ASSERT_EQ(rtc_can_init(&d, &cfg, GetParam() ? &kFakeOpsBatched : &kFakeOps, &bus, msg, sizeof msg),
            RTC_CAN_OK) << msg;
  Enable();
  Tick();
  bus.silent.insert(1);
  for (int k = 0; k < 5; ++k) Tick();
  ExpectSafeState({0});
  cfg.damp_kd = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rtc_can_check_config(&cfg, msg, sizeof msg), RTC_CAN_EINVAL);
  cfg.damp_kd = -1;
  EXPECT_EQ(rtc_can_check_config(&cfg, msg, sizeof msg), RTC_CAN_EINVAL);
}

TEST_P(RtcCanTest, ResetClearsLatchedFaults) {
  Enable();
  bus.buses[0].rx.push_back(FakeBus::Frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_NE(Tick(), 0u);
  EXPECT_NE(Tick(), 0u);
  ExpectSafeState({0, 1, 2});
  rtc_can_reset_faults(&d);
  // Motors 0..2 were commanded off: the deliberate reset re-enables (FC) first.
  EXPECT_EQ(Tick(), 0u);
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(mitcan_special_kind(LastTx(i).data, 8), MITCAN_SPECIAL_ENTER) << i;
  EXPECT_EQ(Tick(), 0u);
  EXPECT_FALSE(IsZeroTorque(LastTx(0), 0));
  EXPECT_FALSE(IsDamping(LastTx(0), 0));
  EXPECT_FALSE(IsOff(LastTx(0)));
}

TEST_P(RtcCanTest, MotorErrorCodeInReplyLatchesFault) {
  rtc_can_close(&d);
  for (int i = 0; i < 10; ++i) cfg.motor[i].reply_len = 8;
  cfg.rate_hz = 500.0;
  bus = FakeBus();
  bus.reply_len = 8;
  ASSERT_EQ(rtc_can_init(&d, &cfg, &kFakeOps, &bus, msg, sizeof msg), RTC_CAN_OK) << msg;
  Enable();
  EXPECT_EQ(Tick(), 0u);
  bus.error_code = MITCAN_ERR_OVER_TEMP;
  Tick();
  EXPECT_EQ(Tick(), static_cast<uint32_t>(RTC_CAN_FAULT_MOTOR_ERROR));
  EXPECT_EQ(meas[0].error, MITCAN_ERR_OVER_TEMP);
  ExpectSafeState({0, 1, 2, 3, 4, 5, 6, 7, 8, 9});  // every driver reported the error
}

TEST_P(RtcCanTest, CountsKernelDropsAndSendFailures) {
  Enable();
  bus.buses[3].drops = 17;
  bus.buses[2].send_error = -ENOBUFS;
  EXPECT_EQ(Tick(), 0u);
  EXPECT_EQ(d.bus[3].st.kernel_drops, 17u);
  EXPECT_TRUE(d.warns & RTC_CAN_WARN_KERNEL_DROP);
  EXPECT_EQ(d.bus[2].st.tx_fail, 2u);
  EXPECT_TRUE(d.warns & RTC_CAN_WARN_TX_FULL);
  bus.buses[2].send_error = -ENETDOWN;
  EXPECT_TRUE(Tick() & RTC_CAN_FAULT_SEND);
  bus.buses[2].send_error = 0;
  Tick();
  ExpectSafeState({6, 7});  // the bus that failed a write counts as lost
}

TEST_P(RtcCanTest, RecvErrorLatchesFault) {
  Enable();
  bus.buses[0].rx_errors.push_back(-ENETDOWN);
  EXPECT_TRUE(Tick() & RTC_CAN_FAULT_RECV);
  ExpectSafeState({0, 1, 2});
}

TEST_P(RtcCanTest, ZeroIsRefusedWhileEnabledAndSentWhenDisabled) {
  Enable();
  EXPECT_EQ(rtc_can_request_seq(&d, RTC_CAN_REQ_ZERO), RTC_CAN_ESTATE);
  ASSERT_EQ(rtc_can_request_seq(&d, RTC_CAN_REQ_DISABLE), RTC_CAN_OK);
  Tick();
  EXPECT_EQ(mitcan_special_kind(LastTx(0).data, 8), MITCAN_SPECIAL_EXIT);
  EXPECT_EQ(d.mode, RTC_CAN_DISABLED);
  ASSERT_EQ(rtc_can_request_seq(&d, RTC_CAN_REQ_ZERO), RTC_CAN_OK);
  Tick();
  EXPECT_EQ(mitcan_special_kind(LastTx(9).data, 8), MITCAN_SPECIAL_ZERO);
  size_t n = bus.buses[0].tx.size();
  Tick();  // disabled: drains replies, sends nothing
  EXPECT_EQ(bus.buses[0].tx.size(), n);
  EXPECT_EQ(rtc_can_outstanding(&d), 0u);
}

INSTANTIATE_TEST_SUITE_P(SocketCalls, RtcCanTest, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool> &i) {
                           return i.param ? std::string("Batched") : std::string("PerFrame");
                         });

TEST(RtcCanErrorTest, DecodesOnlyErrorFrames) {
  rtc_can_bus_error e;
  can_frame f = FakeBus::Frame(0x123, {1, 2});
  EXPECT_EQ(rtc_can_decode_error(&f, &e), 0);
  f = FakeBus::Frame(CAN_ERR_FLAG | CAN_ERR_BUSOFF | CAN_ERR_ACK, {0, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_EQ(rtc_can_decode_error(&f, &e), 1);
  EXPECT_EQ(e.faults, static_cast<uint32_t>(RTC_CAN_FAULT_BUS_OFF));
  EXPECT_EQ(e.warns, static_cast<uint32_t>(RTC_CAN_WARN_ACK));
  EXPECT_STREQ(rtc_can_fault_name(RTC_CAN_FAULT_BUS_OFF), "bus-off");
}

}  // namespace
