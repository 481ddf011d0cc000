// The bridge's run counters, its exit summary line and the JSON summary file.
#pragma once
#include <string>

namespace simb {

struct Counters {
  long long steps = 0;              // control periods simulated
  long long cmds_ok = 0;
  long long rejected_decode = 0;    // wrong size / fingerprint / malformed
  long long rejected_nonfinite = 0; // NaN or Inf in a field
  long long rejected_stale = 0;     // seq did not answer the last state sent
  long long rejected_implausible = 0; // torque beyond the actuator range, gains out of range
  long long rejected_duplicate = 0; // a second command for a seq already answered
  long long rejected_time = 0;      // utime going backwards or ahead of the state answered
  long long damping_fallbacks = 0;  // periods run on the safe command
  long long cmd_timeouts = 0;       // real time: periods without a fresh command
  long long state_resends = 0;      // lockstep: STATE published again while waiting
  long long late_wakeups = 0;       // real time: woke more than one period after the deadline
  long long short_windows = 0;      // real time: under half a period from STATE to taking CMDs
  long long vel_limit_clips = 0;    // joint torques cut at the velocity limit
  long long video_frames = 0;
  long long mujoco_warnings = 0;    // mjData.warning[].number summed
  long long mujoco_warning[8] = {}; // per mjtWarning kind (mjNWARNING = 8 in MuJoCo 2.2)
};

struct Summary {
  Counters c;
  double sim_time = 0, wall_s = 0, rtf = 0;
  // Where the wall time went (s): stepping the world, publishing, waiting for commands.
  double step_s = 0, publish_s = 0, wait_s = 0;
  double torso_z0 = 0, min_torso_z = 0, max_torso_z = 0, final_torso_z = 0;  // m
  std::string mode, result = "ok";  // result: "ok", "interrupted" (signal before the
                                    // duration) or the error
};

std::string summary_line(const Summary& s);
// Writes JSON to path via a temp file + rename. Returns "" or an error.
std::string write_summary_json(const std::string& path, const Summary& s);

}  // namespace simb
