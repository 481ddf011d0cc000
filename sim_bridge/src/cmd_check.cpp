#include "cmd_check.hpp"

#include <cmath>
#include <cstring>

namespace simb {

int cmd_encoded_size() {
  static const int size = [] {
    cosmos_joint_cmd_t zero;
    std::memset(&zero, 0, sizeof zero);
    return cosmos_joint_cmd_t_encoded_size(&zero);
  }();
  return size;
}

static bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

CmdVerdict check_cmd(const void* data, int size, cosmos_joint_cmd_t* out, const double* tau_max) {
  if (data == nullptr || size != cmd_encoded_size()) return CmdVerdict::kBadDecode;
  if (cosmos_joint_cmd_t_decode(data, 0, size, out) != size) return CmdVerdict::kBadDecode;
  const bool finite = all_finite(out->tau_ff, 10) && all_finite(out->q_des, 10) &&
                      all_finite(out->qd_des, 10) && all_finite(out->kp, 10) &&
                      all_finite(out->kd, 10);
  if (!finite) return CmdVerdict::kNonFinite;
  for (int j = 0; j < 10; ++j) {
    if (tau_max && std::fabs(out->tau_ff[j]) > tau_max[j] * (1 + 1e-9)) return CmdVerdict::kImplausible;
    if (!(out->kp[j] >= 0 && out->kp[j] <= kMaxKp && out->kd[j] >= 0 && out->kd[j] <= kMaxKd))
      return CmdVerdict::kImplausible;
    if (std::fabs(out->q_des[j]) > kMaxQDes || std::fabs(out->qd_des[j]) > kMaxQdDes)
      return CmdVerdict::kImplausible;
  }
  return CmdVerdict::kOk;
}

void safe_cmd(double kd, long long seq, cosmos_joint_cmd_t* out) {
  std::memset(out, 0, sizeof *out);
  out->seq = seq;
  for (double& k : out->kd) k = kd;
}

}  // namespace simb
