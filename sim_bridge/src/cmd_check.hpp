// Validation of a raw joint_cmd_t message from the wire: size, fingerprint, finiteness.
#pragma once
#include "cosmos_joint_cmd_t.h"

namespace simb {

enum class CmdVerdict { kOk, kBadDecode, kNonFinite };

// Decodes data[0..size) into *out without allocating (joint_cmd_t is fixed size).
// kBadDecode: wrong size, wrong fingerprint or truncated. kNonFinite: a NaN/Inf field.
// *out is only meaningful for kOk.
CmdVerdict check_cmd(const void* data, int size, cosmos_joint_cmd_t* out);

// The fixed encoded size of joint_cmd_t, bytes.
int cmd_encoded_size();

// The safe command: zero feed-forward, zero stiffness, damping kd on every joint.
void safe_cmd(double kd, long long seq, cosmos_joint_cmd_t* out);

}  // namespace simb
