// sim_bridge: MuJoCo 2.2.2 hosting the Cosmos biped, talking LCM (see README.md).
#include <cstdio>

#include "bridge.hpp"

int main(int argc, char** argv) {
  simb::Options opt;
  std::string err = simb::parse_options(argc, argv, &opt);
  if (err == "--help") {
    std::fputs(simb::usage().c_str(), stdout);
    return simb::kExitOk;
  }
  if (!err.empty()) {
    std::fprintf(stderr, "sim_bridge: %s (see --help)\n", err.c_str());
    return simb::kExitSetup;  // a bad flag or value: one line, exit 2
  }
  simb::Bridge bridge(opt);
  return bridge.run();
}
