// sim_bridge as the bus: its 10 joints answer as MIT-mode CAN motors (ids 1..10 =
// joints in docs/CONVENTIONS.md order, actuator type "cosmos", replies from master id 0).
// Like the firmware: one reply per received frame, FC enters motor mode, FD exits, FE
// zeroes the position; a motor not in motor mode applies no torque. Frames of the wrong
// length, unknown ids, RTR, extended ids and error frames are ignored and counted.
// The firmware's command watchdog: a motor in motor mode that receives no frame for
// kWatchdogS (25 ms) of the clock given to set_time() (the bridge: sim time) leaves
// motor mode by itself (no torque, as after FD), counted in watchdog_exits; only FC
// re-enters. (In lockstep the bridge steps only once every motor has a frame, so there
// it cannot trip; it guards any period that advances without a motor's frame.)
// The socket calls go through rtc_can_ops, so the logic runs on the host against a fake.
#pragma once
#include <string>
#include <vector>

#include "cosmos_joint_cmd_t.h"
#include "cosmos_robot_state_t.h"
#include "rtc_can.h"

namespace simb {

class CanMotors {
 public:
  static constexpr int kMotors = 10;
  struct Counters {
    long long rx = 0, commands = 0, specials = 0, ignored = 0, replies = 0, send_fail = 0;
    long long watchdog_exits = 0;
  };
  static constexpr double kWatchdogS = 0.025;
  // Opens one socket per interface of "can0,can1,..." through ops. Returns "" or an error.
  std::string open(const std::string& if_list, const rtc_can_ops* ops, void* ctx);
  ~CanMotors();
  // Reads every pending frame (no blocking). Returns false on a read error.
  bool drain();
  // Every motor has sent at least one frame since the last period_done().
  bool all_received() const;
  // The joint command the motors' latest frames ask for (disabled motors: zero).
  void command(long long seq, cosmos_joint_cmd_t* out) const;
  // Sends one reply per frame received since the last period_done, from s (q, qd, tau),
  // on the bus each came from, then starts a new period.
  void reply_and_next_period(const cosmos_robot_state_t& s);
  // For poll(): the socket of bus b.
  const std::vector<int>& fds() const { return fds_; }
  const Counters& counters() const { return c_; }
  // One frame (exposed for tests): bus index b.
  void handle(int b, const can_frame& f);
  // The motors' clock, s (monotonic): runs the watchdog at t; frames after it are
  // stamped t.
  void set_time(double t);
  // Motor j (0-based) is in motor mode.
  bool in_motor_mode(int j) const { return m_[j].enabled; }

 private:
  struct Motor {
    bool enabled = false;
    mitcan_cmd cmd{};       // latest command, in the motor's zeroed frame
    double offset = 0;      // rad: joint q at the last FE (reported q = joint q - offset)
    int bus = -1;           // bus the latest frame came on
    int frames = 0;         // frames this period (each gets a reply)
    bool zero_pending = false;
    double last_rx_t = 0;   // clock of the latest frame
  };
  double now_ = 0;
  const rtc_can_ops* ops_ = nullptr;
  void* ctx_ = nullptr;
  std::vector<int> fds_;
  Motor m_[kMotors];
  double last_q_[kMotors] = {};
  Counters c_;
};

}  // namespace simb
