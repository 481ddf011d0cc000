// The daemon's motor backend (--motors lcm|can) on the host: the motor table, backend
// selection, joint state from the motors' replies, and a CAN fault -> the safe state (the
// lost motor commanded off, every other one damped). The CAN side is the driver's fake bus
// (tests/can/fake_bus.h): the host kernel has no AF_CAN (real sockets fail with
// EAFNOSUPPORT); the VM test uses real vcan.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <utility>

#include <linux/can/error.h>

#include "fake_bus.h"

extern "C" {
#include "rtc_gaitlib.h"
#include "rtcd.h"
}

namespace {

TEST(MotorTableTest, TenMotorsOnFourBusesAreSpreadThreeThreeTwoTwo) {
  rtc_can_cfg c;
  char err[256] = "";
  ASSERT_EQ(rtcd_motors_table("vcan0,vcan1,vcan2,vcan3", 1000, &c, err, sizeof err), 0) << err;
  ASSERT_EQ(c.n_buses, 4);
  ASSERT_EQ(c.n_motors, 10);
  int per_bus[4] = {0, 0, 0, 0};
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(c.motor[i].id, i + 1);
    EXPECT_EQ(c.motor[i].type, MITCAN_COSMOS);
    per_bus[c.motor[i].bus]++;
  }
  EXPECT_EQ(per_bus[0], 3);
  EXPECT_EQ(per_bus[1], 3);
  EXPECT_EQ(per_bus[2], 2);
  EXPECT_EQ(per_bus[3], 2);
  EXPECT_STREQ(c.bus[3].ifname, "vcan3");
  EXPECT_EQ(rtc_can_check_config(&c, err, sizeof err), RTC_CAN_OK) << err;
}

TEST(MotorTableTest, ThreeBusesAreRefusedByTheBusLoadCheck) {
  rtc_can_cfg c;
  char err[256] = "";
  ASSERT_EQ(rtcd_motors_table("can0,can1,can2", 1000, &c, err, sizeof err), 0) << err;
  EXPECT_EQ(rtc_can_check_config(&c, err, sizeof err), RTC_CAN_EBUSLOAD);
  EXPECT_NE(std::strstr(err, "can0"), nullptr) << err;
}

TEST(MotorTableTest, EmptyOrTooLongInterfaceNamesAreRefused) {
  rtc_can_cfg c;
  char err[256];
  EXPECT_EQ(rtcd_motors_table("can0,,can1", 1000, &c, err, sizeof err), -1);
  EXPECT_EQ(rtcd_motors_table("", 1000, &c, err, sizeof err), -1);
  EXPECT_EQ(rtcd_motors_table("a_very_long_interface_name", 1000, &c, err, sizeof err), -1);
  EXPECT_EQ(rtcd_motors_table("c0,c1,c2,c3,c4,c5,c6,c7,c8", 1000, &c, err, sizeof err), -1);
}

TEST(MotorTableTest, BackendNamesParse) {
  EXPECT_EQ(rtcd_motors_parse_backend("lcm"), RTCD_MOTORS_LCM);
  EXPECT_EQ(rtcd_motors_parse_backend("can"), RTCD_MOTORS_CAN);
  EXPECT_EQ(rtcd_motors_parse_backend("CAN"), -1);
}

void on_count(const lcm_recv_buf_t*, const char*, void* u) { ++*static_cast<int*>(u); }

class DaemonCanTest : public ::testing::Test {
 protected:
  void Init(int backend) {
    char err[256] = "";
    ASSERT_EQ(rtcd_motors_table("vcan0,vcan1,vcan2,vcan3", 1000, &can_, err, sizeof err), 0);
    bus_.range = mitcan_range_get(MITCAN_COSMOS);
    const rtc_robot_params* rp = rtc_robot();
    for (int l = 0; l < 2; ++l)
      for (int k = 0; k < 3; ++k) bus_.pos[5 * l + 3 + k] = rp->stand_sagittal[k];  // id = j + 1
    rtcd_config c{url_, "RTCCAN_", 0, 1000000, RTCD_VEL_ZERO, 1, 5000, RTC_MODE_STAND, 0.0,
                  nullptr, backend, &can_, &kFakeOps, &bus_};
    ASSERT_EQ(rtcd_init(&d, &c, err, sizeof err), 0) << err;
    inited_ = true;
    lcm_subscribe(d.lcm, "RTCCAN_CMD", on_count, &n_cmd_);
    lcm_subscribe(d.lcm, "RTCCAN_MOTOR_STATUS", on_count, &n_status_);
    std::memset(&st_, 0, sizeof st_);
    st_.imu_quat[0] = 1;
    st_.ankle_force[0][2] = st_.ankle_force[1][2] = -130;
    for (int j = 0; j < RTC_NJ; ++j) st_.q[j] = 0.3;  // not the motors' q: must not be used
  }
  void TearDown() override {
    if (inited_) rtcd_destroy(&d);
  }
  // Feeds the STATE straight in (LCM transport is tested elsewhere) and ticks.
  void Tick(int64_t seq) {
    st_.seq = seq;
    st_.utime = seq * 1000;
    d.state = st_;
    d.state_rx_us = rtcd_now_ns() / 1000;  // fresh (fixed-rate mode: no waiting on the fake fds)
    d.have_state = 1;
    d.new_state = 1;
    rtcd_tick(&d, 0);
    rtcd_poll(&d, 0);
  }
  // Torque fields of the last command frame each motor got (special frames skipped).
  int CountZeroTorqueLastCommands() {
    int zero = 0;
    for (const auto& b : bus_.buses) {
      std::map<int, can_frame> last;
      for (const auto& f : b.tx)
        if (mitcan_special_kind(f.data, f.can_dlc) == MITCAN_SPECIAL_NONE) last[f.can_id] = f;
      for (const auto& kv : last) {
        mitcan_cmd cmd;
        mitcan_unpack_cmd(bus_.range, kv.second.data, kv.second.can_dlc, &cmd);
        if (std::fabs(cmd.t) < 0.2 && cmd.kp == 0 && cmd.kd == 0) ++zero;
      }
    }
    return zero;
  }
  // The safe state in the last frame of every motor: commanded off (FD) or damped (kp 0,
  // kd = the controller's kd_damp, tau_ff 0). Returns {off, damped}; *off_ids the ids off.
  std::pair<int, int> SafeStateOfLastFrames(std::set<int>* off_ids) {
    int off = 0, damped = 0;
    const double lsb_kd = (bus_.range->kd_max - bus_.range->kd_min) / 4095.0;
    for (const auto& b : bus_.buses) {
      std::map<int, can_frame> last;
      for (const auto& f : b.tx) last[f.can_id] = f;
      for (const auto& kv : last) {
        mitcan_cmd cmd;
        if (mitcan_special_kind(kv.second.data, kv.second.can_dlc) == MITCAN_SPECIAL_EXIT) {
          ++off;
          off_ids->insert(kv.first);
          continue;
        }
        mitcan_unpack_cmd(bus_.range, kv.second.data, kv.second.can_dlc, &cmd);
        if (std::fabs(cmd.t) < 0.2 && cmd.kp == 0 && std::fabs(cmd.kd - d.ctl.p.kd_damp) <= lsb_kd)
          ++damped;
      }
    }
    return {off, damped};
  }
  const char* url_ = "udpm://239.255.76.67:7794?ttl=0";  // rt_control tests: 7750-7799
  static rtcd d;
  bool inited_ = false;
  rtc_can_cfg can_;
  FakeBus bus_;
  cosmos_robot_state_t st_;
  int n_cmd_ = 0, n_status_ = 0;
};
rtcd DaemonCanTest::d;

TEST_F(DaemonCanTest, LcmBackendPublishesCmdAndOpensNoBus) {
  Init(RTCD_MOTORS_LCM);
  for (int k = 0; k < 5; ++k) Tick(k);
  // LCM delivers on its own receive thread: wait up to 1 s for the loopback, not one poll
  // (one 50 ms poll counted only 3 of 5 on a loaded machine).
  for (int i = 0; i < 20 && n_cmd_ < 5; ++i) rtcd_poll(&d, 50);
  EXPECT_TRUE(bus_.buses.empty());
  EXPECT_GE(n_cmd_, 4);
  EXPECT_EQ(n_status_, 0);
  EXPECT_DOUBLE_EQ(d.sens.q[3], 0.3);  // joint state from STATE
}

TEST_F(DaemonCanTest, CanBackendSendsFramesUsesTheRepliesAndPublishesNoCmd) {
  Init(RTCD_MOTORS_CAN);
  ASSERT_EQ(bus_.buses.size(), 4u);
  for (int k = 0; k < 50; ++k) Tick(k);
  for (int i = 0; i < 20 && n_status_ < 20; ++i) rtcd_poll(&d, 50);
  EXPECT_EQ(n_cmd_, 0);
  EXPECT_GE(n_status_, 20);  // one per tick; the LCM receive queue (30) may drop a burst
  EXPECT_EQ(d.mot.faults, 0u);
  size_t frames = 0;
  for (const auto& b : bus_.buses) frames += b.tx.size();
  EXPECT_EQ(frames, 50u * 10u);  // one frame per motor per tick (FC first)
  const rtc_robot_params* rp = rtc_robot();
  EXPECT_NEAR(d.sens.q[3], rp->stand_sagittal[1], 1e-3);  // from the reply, not STATE's 0.3
  EXPECT_NEAR(d.sens.q[0], 0.01, 1e-3);                   // fake bus: 0.01 * id
  EXPECT_EQ(d.out.mode, RTC_MODE_STAND);
  double sum_tau = 0;
  for (int j = 0; j < RTC_NJ; ++j) sum_tau += std::fabs(d.out.tau_ff[j]) + d.out.kp[j];
  EXPECT_GT(sum_tau, 1.0);  // standing: real commands go out
  EXPECT_LT(CountZeroTorqueLastCommands(), 10);
}

TEST_F(DaemonCanTest, SilentMotorLatchesWithinThreeTicksIsSwitchedOffAndTheOthersDamped) {
  Init(RTCD_MOTORS_CAN);
  for (int k = 0; k < 20; ++k) Tick(k);
  ASSERT_EQ(d.mot.faults, 0u);
  bus_.silent.insert(4);
  int k = 20;
  while (d.mot.faults == 0 && k < 30) Tick(k++);
  EXPECT_LE(k - 20, 4);  // silent from tick 20: the reply due at 21..23 is missing
  EXPECT_TRUE(d.mot.faults & RTC_CAN_FAULT_NO_REPLY);
  for (int i = 0; i < 3; ++i) Tick(k++);
  std::set<int> off;
  EXPECT_EQ(SafeStateOfLastFrames(&off), std::make_pair(1, 9));  // not limp: nine damped
  EXPECT_EQ(off, std::set<int>{4});
  EXPECT_EQ(CountZeroTorqueLastCommands(), 0);
  for (int j = 0; j < RTC_NJ; ++j) {  // the output mirrors it
    EXPECT_EQ(d.out.tau_ff[j], 0.0);
    EXPECT_EQ(d.out.kp[j], 0.0);
    EXPECT_EQ(d.out.kd[j], j == 3 ? 0.0 : d.ctl.p.kd_damp) << j;
  }
  cosmos_motor_status_t s;
  rtcd_motors_status(&d.mot, 0, &s);
  EXPECT_TRUE(s.fault[3] & RTC_CAN_MFAULT_NO_REPLY);
  EXPECT_TRUE(s.fault[0] & (RTC_CAN_FAULT_NO_REPLY << 8));
  EXPECT_GT(d.mot.zero_ticks, 2);
}

TEST_F(DaemonCanTest, LocalResetClearsTheCanFaultOnceTheMotorAnswersAgain) {
  Init(RTCD_MOTORS_CAN);
  for (int k = 0; k < 10; ++k) Tick(k);
  bus_.silent.insert(7);
  for (int k = 10; k < 16; ++k) Tick(k);
  ASSERT_TRUE(d.mot.faults & RTC_CAN_FAULT_NO_REPLY);
  bus_.silent.clear();
  Tick(16);
  EXPECT_TRUE(d.mot.faults & RTC_CAN_FAULT_NO_REPLY);  // latched until a reset
  static volatile sig_atomic_t reset = 0;  // what SIGUSR1 sets in rt_control
  d.cfg.local_reset = &reset;
  reset = 1;
  Tick(17);
  Tick(18);
  EXPECT_EQ(d.mot.faults, 0u);
}

TEST_F(DaemonCanTest, BusOffErrorFrameSwitchesThatBusOffAndDampsTheRest) {
  Init(RTCD_MOTORS_CAN);
  for (int k = 0; k < 10; ++k) Tick(k);
  can_frame e{};
  e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  e.can_dlc = 8;
  bus_.buses[1].rx.push_back(e);
  Tick(10);
  Tick(11);
  EXPECT_TRUE(d.mot.faults & RTC_CAN_FAULT_BUS_OFF);
  std::set<int> off;
  EXPECT_EQ(SafeStateOfLastFrames(&off), std::make_pair(3, 7));
  EXPECT_EQ(off, (std::set<int>{4, 5, 6}));  // bus 1 holds motors 4, 5, 6
  cosmos_motor_status_t s;
  rtcd_motors_status(&d.mot, 0, &s);
  EXPECT_EQ(s.bus_state[1], 3);
  EXPECT_EQ(s.bus_state[0], 0);
}

TEST_F(DaemonCanTest, InitFailureOfTheBusIsReportedInOneSentence) {
  bus_.open_error = -EAFNOSUPPORT;
  char err[256] = "";
  ASSERT_EQ(rtcd_motors_table("vcan0,vcan1,vcan2,vcan3", 1000, &can_, err, sizeof err), 0);
  rtcd_config c{url_, "RTCCAN_", 0, 1000000, RTCD_VEL_ZERO, 1, 5000, RTC_MODE_STAND, 0.0,
                nullptr, RTCD_MOTORS_CAN, &can_, &kFakeOps, &bus_};
  EXPECT_EQ(rtcd_init(&d, &c, err, sizeof err), -1);
  EXPECT_NE(std::strstr(err, "vcan0"), nullptr) << err;
  rtcd_destroy(&d);
}

}  // namespace
