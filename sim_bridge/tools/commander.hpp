// A minimal lockstep commander: subscribes to <prefix>STATE and answers every state with
// a joint_cmd_t on <prefix>CMD carrying the same seq. Used by pd_hold and null_cmd.
#pragma once
#include <string>

#include "cosmos_joint_cmd_t.h"
#include "cosmos_robot_state_t.h"

namespace simb {

struct CommanderOptions {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string prefix = "COSMOS_";
  int idle_exit_ms = 3000;  // exit after this long without a state, once one has come (0: never)
};

// Fills cmd (seq already set) for state s. Must not allocate.
typedef void (*CommandFn)(const cosmos_robot_state_t& s, cosmos_joint_cmd_t* cmd, void* user);

// Parses the common options (--lcm-url, --prefix, --idle-exit-ms) out of argv, leaving
// the others for the caller in *rest (argv[0] first). Returns "" or an error.
std::string parse_commander_options(int argc, char** argv, CommanderOptions* o,
                                    int* rest_argc, char** rest_argv);

// Runs until SIGINT/SIGTERM or the idle exit. Returns a process exit code; prints one
// line on error. `name` prefixes messages.
int run_commander(const char* name, const CommanderOptions& o, CommandFn fn, void* user);

}  // namespace simb
