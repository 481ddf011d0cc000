// null_cmd: the trivial commander for benchmarks. Answers every STATE at once with a
// constant command (zero torque, zero gains unless --kd is given), so the closed loop
// measures transport and simulation, not control.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "commander.hpp"
#include "cosmos_joints.hpp"

namespace {
void null_fill(const cosmos_robot_state_t&, cosmos_joint_cmd_t* c, void* user) {
  const double kd = *static_cast<const double*>(user);
  for (int j = 0; j < simb::kNJ; ++j) c->kd[j] = kd;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))) {
    std::puts("usage: null_cmd [--lcm-url U] [--prefix P] [--idle-exit-ms MS] [--kd KD]\n"
              "  (answers every STATE with a constant zero-torque command)");
    return 0;
  }
  simb::CommanderOptions co;
  int n = 0;
  char** rest = new char*[argc + 1];
  std::string err = simb::parse_commander_options(argc, argv, &co, &n, rest);
  static double kd = 0;
  if (err.empty() && n == 3 && !std::strcmp(rest[1], "--kd")) {
    char* end = nullptr;
    kd = std::strtod(rest[2], &end);
    if (*end || !std::isfinite(kd) || kd < 0) err = "bad value for --kd";
  } else if (err.empty() && n != 1) {
    err = std::string("unknown option: ") + rest[1];
  }
  delete[] rest;
  if (!err.empty()) {
    std::fprintf(stderr, "null_cmd: %s\n", err.c_str());
    return 2;
  }
  return simb::run_commander("null_cmd", co, null_fill, &kd);
}
