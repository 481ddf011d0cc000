// The rt_control process itself (real time, real udpm LCM): how it ends.
//  - sensors lost (no STATE) -> the controller damps after --stale-ms, and the process
//    exits by itself with 5 after --sensor-loss-exit-ms, bounded;
//  - stopped (SIGTERM) with a latched controller fault -> exit 4;
//  - stopped with no fault -> exit 0.
#include <gtest/gtest.h>
#include <lcm/lcm.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cosmos_controller_telemetry_t.h"
#include "cosmos_joint_cmd_t.h"
#include "cosmos_robot_state_t.h"
#include "proc_helpers.hpp"

extern "C" {
#include "rtc/rtc.h"
#include "rtc_gaitlib.h"
#include "rtcd.h"  /* RTCD_BAD_SENSOR_N */
}

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// rt_control in real time on its own port and prefix; stderr kept for the summary.
class DaemonExitTest : public ::testing::Test {
 protected:
  void SetUp() override {
    lcm_ = lcm_create(url_.c_str());
    ASSERT_NE(lcm_, nullptr);
    std::memset(&st_, 0, sizeof st_);
    const rtc_robot_params* rp = rtc_robot();
    for (int l = 0; l < 2; ++l)
      for (int k = 0; k < 3; ++k) st_.q[5 * l + 2 + k] = rp->stand_sagittal[k];
    st_.imu_quat[0] = 1;
    st_.ankle_force[0][2] = st_.ankle_force[1][2] = -130;
  }
  void TearDown() override { lcm_destroy(lcm_); }
  std::unique_ptr<simtest::Proc> Start(const std::vector<std::string>& extra) {
    std::vector<std::string> a = {RTC_CONTROL_BIN, "--realtime", "--no-mlock", "--mode", "stand",
                                  "--velocity-source=zero", "--lcm-url", url_, "--prefix", pre_,
                                  "--telemetry-every", "10"};
    a.insert(a.end(), extra.begin(), extra.end());
    std::unique_ptr<simtest::Proc> p(new simtest::Proc(a, "/dev/null", err_));
    std::this_thread::sleep_for(std::chrono::milliseconds(700));  // its LCM pool primed
    return p;
  }
  // SIGTERM, then its exit code; *log = its stderr.
  int Stop(simtest::Proc& p, std::string* log) {
    p.signal(SIGTERM);
    const int rc = p.wait(10.0);
    *log = simtest::slurp(err_);
    return rc;
  }
  // STATE every 2 ms for `seconds` (fresh: the daemon stamps arrival time).
  // n messages 2 ms apart, however long a loaded machine makes that take.
  void PublishN(int n) {
    unsigned char buf[4096];
    for (int k = 0; k < n; ++k) {
      st_.seq = ++seq_;
      st_.utime = seq_ * 2000;
      const int len = cosmos_robot_state_t_encode(buf, 0, sizeof buf, &st_);
      lcm_publish(lcm_, (pre_ + "STATE").c_str(), buf, len);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  void Publish(double seconds) {
    const auto t0 = Clock::now();
    unsigned char buf[4096];
    while (since(t0) < seconds) {
      st_.seq = ++seq_;
      st_.utime = seq_ * 2000;
      const int n = cosmos_robot_state_t_encode(buf, 0, sizeof buf, &st_);
      lcm_publish(lcm_, (pre_ + "STATE").c_str(), buf, n);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  std::vector<cosmos_controller_telemetry_t> Telemetry(simtest::Recorder& rec) {
    std::vector<cosmos_controller_telemetry_t> out;
    for (const auto& m : rec.messages(pre_ + "TELEMETRY")) {
      cosmos_controller_telemetry_t t;
      if (cosmos_controller_telemetry_t_decode(m.data(), 0, static_cast<int>(m.size()), &t) > 0)
        out.push_back(t);
    }
    return out;
  }
  const std::string url_ = simtest::url_for(7795);  // rt_control tests: 7790-7799
  const std::string pre_ = simtest::prefix_for("exit");
  const std::string err_ = simtest::tmp_path("rtc_exit_stderr.log");
  lcm_t* lcm_ = nullptr;
  cosmos_robot_state_t st_;
  long long seq_ = 0;
};

TEST_F(DaemonExitTest, SensorLossDampsThenExitsFiveByItselfWithinTheBound) {
  simtest::Recorder rec(url_, {pre_ + "TELEMETRY", pre_ + "CMD"});
  ASSERT_TRUE(rec.ok());
  auto p = Start({"--stale-ms", "200", "--sensor-loss-exit-ms", "600"});
  Publish(1.0);
  const auto lost = Clock::now();
  const int rc = p->wait(10.0);
  const double t_exit = since(lost);
  const std::string log = simtest::slurp(err_);
  ASSERT_EQ(rc, 5) << log;
  // Not before the bound (less a little: the last STATEs may have been dropped), and
  // bounded (0.6 s + the load of a shared machine).
  EXPECT_GE(t_exit, 0.5) << "exited before the bound";
  EXPECT_LT(t_exit, 3.0) << "no bounded exit";
  EXPECT_NE(log.find("sensors lost"), std::string::npos) << log;
  // It stood while STATE came, then damped (stale sensor) before it exited.
  const auto tel = Telemetry(rec);
  ASSERT_FALSE(tel.empty());
  bool stood = false;
  for (const auto& t : tel) stood |= t.mode == RTC_MODE_STAND && t.faults == 0;
  EXPECT_TRUE(stood);
  EXPECT_TRUE(tel.back().faults & RTC_FAULT_STALE_SENSOR) << tel.back().faults;
  const auto cmds = rec.messages(pre_ + "CMD");
  ASSERT_FALSE(cmds.empty());
  cosmos_joint_cmd_t c;
  ASSERT_GT(cosmos_joint_cmd_t_decode(cmds.back().data(), 0, static_cast<int>(cmds.back().size()), &c), 0);
  for (int j = 0; j < RTC_NJ; ++j) {  // the last command it sent: damping
    EXPECT_EQ(c.tau_ff[j], 0.0) << j;
    EXPECT_EQ(c.kp[j], 0.0) << j;
    EXPECT_GT(c.kd[j], 0.0) << j;
  }
}

TEST_F(DaemonExitTest, StoppedWithALatchedFaultExitsFour) {
  auto p = Start({"--stale-ms", "1000", "--sensor-loss-exit-ms", "0"});
  Publish(0.3);
  // A run of RTCD_BAD_SENSOR_N bad samples latches the daemon's bad-sensor fault; sent by
  // count, since a loaded machine fits fewer than that into a fixed time window.
  st_.imu_gyro[0] = std::numeric_limits<double>::quiet_NaN();
  PublishN(2 * RTCD_BAD_SENSOR_N);
  st_.imu_gyro[0] = 0;
  Publish(0.3);  // good data again: the fault stays latched (no RESET)
  std::string log;
  EXPECT_EQ(Stop(*p, &log), 4) << log;
  EXPECT_NE(log.find("ended with a latched fault"), std::string::npos) << log;
}

TEST_F(DaemonExitTest, StoppedWithoutAFaultExitsZero) {
  auto p = Start({"--stale-ms", "1000", "--sensor-loss-exit-ms", "0"});
  Publish(0.5);
  std::string log;
  EXPECT_EQ(Stop(*p, &log), 0) << log;
  EXPECT_NE(log.find("faults 0x0"), std::string::npos) << log;
}

TEST(DaemonExitOptionsTest, SensorLossBoundMustExceedTheStaleLimit) {
  simtest::Proc p({RTC_CONTROL_BIN, "--realtime", "--no-mlock", "--stale-ms", "500",
                   "--sensor-loss-exit-ms", "500"});
  EXPECT_EQ(p.wait(10.0), 2);  // a usage error: nothing ran
}

// A bad command line is a usage error: exit 2 and one line on stderr that names the
// flag, before anything starts (an unknown flag, a value out of range, one missing).
TEST(DaemonExitOptionsTest, BadFlagsExit2WithOneLine) {
  const std::string err = simtest::tmp_path("rtc_badflag.err");
  const std::vector<std::vector<std::string>> bad = {
      {"--no-such-flag"}, {"--rate", "0"}, {"--priority", "100"}, {"--stale-ms", "x"},
      {"--prefix", std::string(33, 'P')}, {"--timeout-ms"}, {"--mode", "run"}};
  for (const auto& args : bad) {
    std::vector<std::string> argv = {RTC_CONTROL_BIN, "--lockstep"};
    argv.insert(argv.end(), args.begin(), args.end());
    simtest::Proc p(argv, "/dev/null", err);
    EXPECT_EQ(p.wait(10.0), 2) << args[0];
    std::string text = simtest::slurp(err);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    EXPECT_EQ(text.find('\n'), std::string::npos) << "more than one line: " << text;
    EXPECT_NE(text.find(args[0]), std::string::npos) << text;
  }
  std::remove(err.c_str());
}

}  // namespace
