// The sim_bridge daemon: one World, its LCM link and the lockstep / real-time loops.
#pragma once
#include <lcm/lcm.h>

#include <vector>
#include <memory>
#include <string>

#include "can_motors.hpp"
#include "cmd_check.hpp"
#include "options.hpp"
#include "renderer.hpp"
#include "summary.hpp"
#include "world.hpp"

namespace simb {

// Exit codes of the daemon.
enum Exit { kExitOk = 0, kExitUsage = 1, kExitSetup = 2, kExitTimeout = 3, kExitRuntime = 4 };

class Bridge {
 public:
  explicit Bridge(const Options& o) : opt_(o) {}
  ~Bridge();
  // Loads, connects and runs to the end. Prints one line on error; returns an Exit code.
  int run();

 private:
  std::string setup();
  int run_lockstep();
  int run_realtime();
  enum class Wait { kAnswered, kTimeout, kStopped, kLcmError };
  // Lockstep: handles LCM until the pending seq is settled, resending the state meanwhile.
  Wait wait_for_answer();
  bool wait_can(int timeout_ms);  // CAN: true once every motor has sent its frame
  void step_period(const cosmos_joint_cmd_t& chosen, bool chosen_safe);
  void publish_state();
  void publish_truth();
  void publish_status();
  void maybe_render();
  int finish(int code, const std::string& error);
  static void on_cmd(const lcm_recv_buf_t* rbuf, const char* channel, void* self);

  Options opt_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Renderer> video_;
  std::unique_ptr<CanMotors> can_;  // --motors can: the joints answer on CAN
  lcm_t* lcm_ = nullptr;
  std::string ch_state_, ch_cmd_, ch_gt_, ch_status_;
  int substeps_ = 2;
  long long seq_ = 0;          // seq of the last published state
  Summary sum_;
  double wall_start_ = 0;
  double next_frame_t_ = 0;

  // Inbox, filled by on_cmd. Lockstep: answered when a message settles the pending seq.
  bool answered_ = false;
  bool answer_safe_ = false;   // the answer was rejected: the tick runs on the safe command
  cosmos_joint_cmd_t answer_{};
  double last_ok_wall_ = -1;   // real time: wall time of the newest good command
  long long answered_seq_ = -1; // the seq the accepted command answered
  long long last_cmd_utime_ = 0; // utime of the last accepted command
  bool interrupted_ = false;

  // Commands wait in this ring (latency_periods + 1 slots, sized at set-up) before they
  // are applied; it starts full of safe commands.
  struct Queued {
    cosmos_joint_cmd_t cmd;
    bool safe;
  };
  std::vector<Queued> ring_;
  size_t ring_pos_ = 0;
};

// Seconds of CLOCK_MONOTONIC.
double mono_now();

}  // namespace simb
