// libFuzzer target: sim_bridge's CMD validation (check_cmd) behind the lcm-gen decoder.
// The whole input is one datagram. Asserted for an accepted command: every field finite,
// |tau_ff| within the actuator range (200 N m here), gains and targets within bounds.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "cmd_check.hpp"

#define CHECK(c) \
  do {           \
    if (!(c)) __builtin_trap(); \
  } while (0)

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const double tau_max[10] = {200, 200, 200, 200, 200, 200, 200, 200, 200, 200};
  cosmos_joint_cmd_t m;
  const int n = size > (1u << 20) ? -1 : static_cast<int>(size);
  if (simb::check_cmd(data, n, &m, tau_max) != simb::CmdVerdict::kOk) return 0;
  for (int j = 0; j < 10; ++j) {
    CHECK(std::isfinite(m.tau_ff[j]) && std::fabs(m.tau_ff[j]) <= 200 * (1 + 1e-9));
    CHECK(m.kp[j] >= 0 && m.kp[j] <= simb::kMaxKp && m.kd[j] >= 0 && m.kd[j] <= simb::kMaxKd);
    CHECK(std::fabs(m.q_des[j]) <= simb::kMaxQDes && std::fabs(m.qd_des[j]) <= simb::kMaxQdDes);
  }
  return 0;
}
