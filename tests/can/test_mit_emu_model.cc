// mit_motor_emu's motor logic (the board the VM test talks to): FC/FD and the
// firmware's command watchdog, on an explicit clock.
#include <gtest/gtest.h>

#include "mit_emu_model.h"

namespace {

// The reply's torque field is 12 bits over +-200 N m: 0 reads back within half an LSB.
constexpr double kHalfLsb = 0.5 * 400.0 / 4095.0 + 1e-9;

struct Frame {
  uint8_t d[8];
};

Frame Special(mitcan_special s) {
  Frame f;
  mitcan_pack_special(s, f.d);
  return f;
}

Frame Torque(double t) {
  Frame f;
  const mitcan_cmd c{0, 0, 0, 0, t};
  mitcan_pack_cmd(mitcan_range_get(MITCAN_COSMOS), &c, f.d);
  return f;
}

class MitEmuModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    p.r = mitcan_range_get(MITCAN_COSMOS);
    p.inertia = 0.05;
    p.damping = 0.5;
    p.watchdog_s = MIT_EMU_DEFAULT_WATCHDOG_S;
    mit_emu_motor_init(&m, 0.0);
  }
  int Send(const Frame &f, double t) { return mit_emu_frame(&p, &m, f.d, 8, t); }
  double ReplyTorque() {
    uint8_t out[8];
    const int n = mit_emu_reply(&p, &m, 3, 6, out);
    mitcan_reply r;
    EXPECT_EQ(mitcan_parse_reply(p.r, out, static_cast<size_t>(n), &r), 0);
    EXPECT_EQ(r.id, 3);
    return r.t;
  }
  mit_emu_params p{};
  mit_emu_motor m;
};

TEST_F(MitEmuModelTest, CommandsEveryMillisecondKeepMotorModeAndTorque) {
  ASSERT_EQ(Send(Special(MITCAN_SPECIAL_ENTER), 0.0), 1);
  for (int k = 1; k <= 100; ++k) ASSERT_EQ(Send(Torque(10.0), 1e-3 * k), 1);
  EXPECT_EQ(m.enabled, 1);
  EXPECT_EQ(m.watchdog_trips, 0);
  EXPECT_NEAR(ReplyTorque(), 10.0, 0.1);
}

TEST_F(MitEmuModelTest, NoCommandFor25MsLeavesMotorModeAndRepliesSayZeroTorque) {
  Send(Special(MITCAN_SPECIAL_ENTER), 0.0);
  Send(Torque(10.0), 0.001);
  EXPECT_EQ(mit_emu_watchdog(&p, &m, 0.026), 0);  // 25 ms since the last frame: still on
  EXPECT_EQ(m.enabled, 1);
  EXPECT_EQ(mit_emu_watchdog(&p, &m, 0.0261), 1);  // just over 25 ms: trips, once
  EXPECT_EQ(mit_emu_watchdog(&p, &m, 0.030), 0);
  EXPECT_EQ(m.enabled, 0);
  EXPECT_EQ(m.watchdog_trips, 1);
  // Commands now are answered (with torque 0) but do not re-enter motor mode.
  Send(Torque(10.0), 0.031);
  EXPECT_EQ(m.enabled, 0);
  EXPECT_NEAR(ReplyTorque(), 0.0, kHalfLsb);
  Send(Special(MITCAN_SPECIAL_ENTER), 0.032);  // only FC does
  Send(Torque(10.0), 0.033);
  Send(Torque(10.0), 0.034);
  EXPECT_EQ(m.enabled, 1);
  EXPECT_NEAR(ReplyTorque(), 10.0, 0.1);
}

TEST_F(MitEmuModelTest, AFrameAfterTheGapIsCheckedBeforeItIsApplied) {
  // No poll wake-up in between: the late frame itself finds the timer expired.
  Send(Special(MITCAN_SPECIAL_ENTER), 0.0);
  Send(Torque(10.0), 0.001);
  Send(Torque(10.0), 0.040);
  EXPECT_EQ(m.enabled, 0);
  EXPECT_EQ(m.watchdog_trips, 1);
  EXPECT_NEAR(ReplyTorque(), 0.0, kHalfLsb);
}

TEST_F(MitEmuModelTest, DisabledOrWatchdogOffNeverTrips) {
  EXPECT_EQ(mit_emu_watchdog(&p, &m, 10.0), 0);  // never entered motor mode
  p.watchdog_s = 0;
  Send(Special(MITCAN_SPECIAL_ENTER), 0.0);
  EXPECT_EQ(mit_emu_watchdog(&p, &m, 10.0), 0);
  EXPECT_EQ(m.enabled, 1);
}

TEST_F(MitEmuModelTest, ExitFrameZeroesTorqueAtOnce) {
  Send(Special(MITCAN_SPECIAL_ENTER), 0.0);
  Send(Torque(10.0), 0.001);
  Send(Torque(10.0), 0.002);
  Send(Special(MITCAN_SPECIAL_EXIT), 0.003);
  EXPECT_EQ(m.enabled, 0);
  EXPECT_NEAR(ReplyTorque(), 0.0, kHalfLsb);
  EXPECT_EQ(mit_emu_frame(&p, &m, Torque(1).d, 6, 0.004), 0);  // not a command length
}

}  // namespace
