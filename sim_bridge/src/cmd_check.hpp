// Validation of a raw joint_cmd_t message from the wire: size, fingerprint, finiteness.
#pragma once
#include "cosmos_joint_cmd_t.h"

namespace simb {

enum class CmdVerdict { kOk, kBadDecode, kNonFinite, kImplausible };

// Plausible command bounds: beyond them a command is dropped (kImplausible), never clamped.
constexpr double kMaxKp = 5000;    // N m / rad
constexpr double kMaxKd = 500;     // N m s / rad
constexpr double kMaxQDes = 10;    // rad
constexpr double kMaxQdDes = 100;  // rad/s

// Decodes data[0..size) into *out without allocating (joint_cmd_t is fixed size).
// kBadDecode: wrong size, wrong fingerprint or truncated. kNonFinite: a NaN/Inf field.
// kImplausible: |tau_ff| beyond the actuator's range tau_max[j] (nullptr: not checked),
// kp or kd negative or beyond kMaxKp / kMaxKd, |q_des| > kMaxQDes, |qd_des| > kMaxQdDes.
// *out is only meaningful for kOk.
CmdVerdict check_cmd(const void* data, int size, cosmos_joint_cmd_t* out,
                     const double* tau_max = nullptr);

// The fixed encoded size of joint_cmd_t, bytes.
int cmd_encoded_size();

// The safe command: zero feed-forward, zero stiffness, damping kd on every joint.
void safe_cmd(double kd, long long seq, cosmos_joint_cmd_t* out);

}  // namespace simb
