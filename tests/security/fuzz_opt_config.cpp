// libFuzzer target: offline_opt's config loader (offline_opt/app/config.cpp, parse_config),
// the whole input one config file; relative paths resolve against offline_opt/configs, so
// the committed configs in the seed corpus load. Asserted: it returns (no exception, no
// crash); a rejection is one non-empty line; an accepted config holds only values in the
// ranges the loader promises (integers never wrapped).
#include <cstddef>
#include <cstdint>
#include <string>

#include "config.hpp"

#define STR1(x) #x
#define STR(x) STR1(x)

#define CHECK(c) \
  do {           \
    if (!(c)) __builtin_trap(); \
  } while (0)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cosmos::opt::Config cfg;
  std::string err;
  if (!cosmos::opt::parse_config(text, STR(FUZZ_CONFIG_DIR), &cfg, &err)) {
    CHECK(!err.empty() && err.find('\n') == std::string::npos && err.find('\r') == std::string::npos);
    return 0;
  }
  CHECK(!cfg.gaits.empty() && cfg.max_iter >= 0 && cfg.threads >= 1 && cfg.threads <= 64);
  for (const auto& g : cfg.gaits) {
    CHECK(g.f.steps >= 1 && g.f.steps <= 8);
    CHECK(g.f.nodes_per_step >= 3 && g.f.nodes_per_step <= 41 && g.f.nodes_per_step % 2 == 1);
    CHECK(g.speed_mps >= 0 && g.speed_mps <= 1.5);
    CHECK(!g.name.empty() && g.name[0] != '.' && g.name.find('/') == std::string::npos);
  }
  return 0;
}
