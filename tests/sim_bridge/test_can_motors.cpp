// sim_bridge's joints as MIT CAN motors, against the CAN layer's fake bus (the host
// kernel has no AF_CAN): one reply per frame on the frame's bus, FC/FD/FE honoured,
// malformed frames ignored and counted, the command the frames ask for.
#include <gtest/gtest.h>

#include <cmath>

#include "can_motors.hpp"
#include "fake_bus.h"

namespace {

can_frame Cmd(int id, double p, double v, double kp, double kd, double t) {
  can_frame f{};
  f.can_id = static_cast<canid_t>(id);
  f.can_dlc = 8;
  mitcan_cmd c{p, v, kp, kd, t};
  mitcan_pack_cmd(mitcan_range_get(MITCAN_COSMOS), &c, f.data);
  return f;
}

can_frame Special(int id, mitcan_special s) {
  can_frame f{};
  f.can_id = static_cast<canid_t>(id);
  f.can_dlc = 8;
  mitcan_pack_special(s, f.data);
  return f;
}

class CanMotorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    bus_.auto_reply = false;
    ASSERT_EQ(m_.open("vcan0,vcan1", &kFakeOps, &bus_), "");
    std::memset(&st_, 0, sizeof st_);
    for (int j = 0; j < 10; ++j) st_.q[j] = 0.1 * (j + 1), st_.qd[j] = -0.5, st_.tau[j] = 3.0;
  }
  FakeBus bus_;
  simb::CanMotors m_;
  cosmos_robot_state_t st_;
};

TEST_F(CanMotorsTest, CommandsApplyOnlyInMotorModeAndEachFrameGetsOneReply) {
  for (int id = 1; id <= 10; ++id) m_.handle(id <= 5 ? 0 : 1, Special(id, MITCAN_SPECIAL_ENTER));
  EXPECT_TRUE(m_.all_received());
  m_.reply_and_next_period(st_);
  EXPECT_EQ(bus_.buses[0].tx.size(), 5u);
  EXPECT_EQ(bus_.buses[1].tx.size(), 5u);
  EXPECT_FALSE(m_.all_received());
  for (int id = 1; id <= 10; ++id) m_.handle(id <= 5 ? 0 : 1, Cmd(id, 0.2, 0.1, 50, 1, 10));
  m_.handle(0, Cmd(3, 0.2, 0.1, 50, 1, 10));  // a second frame: a second reply
  cosmos_joint_cmd_t c;
  m_.command(7, &c);
  EXPECT_EQ(c.seq, 7);
  EXPECT_NEAR(c.tau_ff[4], 10, 0.1);
  EXPECT_NEAR(c.q_des[9], 0.2, 1e-3);
  EXPECT_NEAR(c.kp[0], 50, 0.2);
  m_.reply_and_next_period(st_);
  EXPECT_EQ(bus_.buses[0].tx.size(), 5u + 6u);
  mitcan_reply r;
  const can_frame& last = bus_.buses[1].tx.back();
  ASSERT_EQ(mitcan_parse_reply(mitcan_range_get(MITCAN_COSMOS), last.data, last.can_dlc, &r), 0);
  EXPECT_EQ(r.id, 10);
  EXPECT_NEAR(r.p, 1.0, 1e-3);
  EXPECT_NEAR(r.v, -0.5, 0.01);
  EXPECT_NEAR(r.t, 3.0, 0.1);
  m_.handle(0, Special(1, MITCAN_SPECIAL_EXIT));
  m_.command(8, &c);
  EXPECT_EQ(c.tau_ff[0], 0.0);
  EXPECT_EQ(c.kp[0], 0.0);
}

TEST_F(CanMotorsTest, ZeroFrameMovesTheReportedOrigin) {
  m_.handle(0, Special(2, MITCAN_SPECIAL_ZERO));
  m_.reply_and_next_period(st_);
  m_.handle(0, Special(2, MITCAN_SPECIAL_ENTER));
  st_.q[1] = 0.5;
  m_.reply_and_next_period(st_);
  mitcan_reply r;
  const can_frame& f = bus_.buses[0].tx.back();
  ASSERT_EQ(mitcan_parse_reply(mitcan_range_get(MITCAN_COSMOS), f.data, f.can_dlc, &r), 0);
  EXPECT_NEAR(r.p, 0.5 - 0.2, 1e-3);  // zeroed at q = 0.2
}

TEST_F(CanMotorsTest, MalformedFramesAreIgnoredAndCounted) {
  can_frame f = Cmd(1, 0, 0, 0, 0, 0);
  f.can_dlc = 7;
  m_.handle(0, f);
  m_.handle(0, Cmd(11, 0, 0, 0, 0, 0));
  can_frame r = Cmd(1, 0, 0, 0, 0, 0);
  r.can_id |= CAN_RTR_FLAG;
  m_.handle(0, r);
  can_frame e = Cmd(1, 0, 0, 0, 0, 0);
  e.can_id |= CAN_EFF_FLAG;
  m_.handle(0, e);
  EXPECT_EQ(m_.counters().ignored, 4);
  m_.reply_and_next_period(st_);
  EXPECT_TRUE(bus_.buses[0].tx.empty());
}

TEST_F(CanMotorsTest, DrainReadsEveryBus) {
  bus_.buses[1].rx.push_back(Special(6, MITCAN_SPECIAL_ENTER));
  bus_.buses[0].rx.push_back(Special(1, MITCAN_SPECIAL_ENTER));
  ASSERT_TRUE(m_.drain());
  EXPECT_EQ(m_.counters().specials, 2);
  m_.reply_and_next_period(st_);
  EXPECT_EQ(bus_.buses[1].tx.size(), 1u);
  EXPECT_EQ(bus_.buses[0].tx.size(), 1u);
}

TEST_F(CanMotorsTest, NoFrameFor25MsLeavesMotorModeLikeTheFirmwareWatchdog) {
  m_.set_time(0.0);
  for (int id = 1; id <= 2; ++id) m_.handle(0, Special(id, MITCAN_SPECIAL_ENTER));
  m_.set_time(0.001);
  for (int id = 1; id <= 2; ++id) m_.handle(0, Cmd(id, 0, 0, 0, 0, 20));
  for (int k = 2; k <= 26; ++k) {  // motor 2 keeps getting a frame every ms, motor 1 none
    m_.set_time(0.001 * k);
    m_.handle(0, Cmd(2, 0, 0, 0, 0, 20));
  }
  EXPECT_TRUE(m_.in_motor_mode(0));  // 25 ms since its last frame: not yet
  m_.set_time(0.0265);
  EXPECT_FALSE(m_.in_motor_mode(0));
  EXPECT_TRUE(m_.in_motor_mode(1));
  EXPECT_EQ(m_.counters().watchdog_exits, 1);
  cosmos_joint_cmd_t c;
  m_.command(1, &c);
  EXPECT_EQ(c.tau_ff[0], 0.0);  // no torque out of motor mode
  EXPECT_NEAR(c.tau_ff[1], 20, 0.1);
  m_.handle(0, Cmd(1, 0, 0, 0, 0, 20));  // a command does not re-enter, only FC does
  m_.command(2, &c);
  EXPECT_EQ(c.tau_ff[0], 0.0);
  m_.handle(0, Special(1, MITCAN_SPECIAL_ENTER));
  m_.handle(0, Cmd(1, 0, 0, 0, 0, 20));
  m_.command(3, &c);
  EXPECT_NEAR(c.tau_ff[0], 20, 0.1);
  m_.handle(0, Special(1, MITCAN_SPECIAL_EXIT));  // disabled motors never trip
  m_.handle(0, Special(2, MITCAN_SPECIAL_EXIT));
  m_.set_time(20.0);
  EXPECT_EQ(m_.counters().watchdog_exits, 1);
}

TEST(CanMotorsOpenTest, ABadInterfaceListOrSocketErrorIsOneSentence) {
  FakeBus bus;
  simb::CanMotors m;
  EXPECT_NE(m.open("vcan0,,vcan1", &kFakeOps, &bus), "");
  FakeBus bus2;
  bus2.open_error = -EAFNOSUPPORT;
  simb::CanMotors m2;
  const std::string e = m2.open("vcan0", &kFakeOps, &bus2);
  EXPECT_NE(e.find("vcan0"), std::string::npos) << e;
}

}  // namespace
