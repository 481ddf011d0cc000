// The interface order of the 10 actuated joints (docs/CONVENTIONS.md).
#pragma once

namespace simb {

constexpr int kNJ = 10;
constexpr const char* kJointNames[kNJ] = {
    "l_hip_roll", "l_hip_yaw", "l_hip_pitch", "l_knee", "l_ankle",
    "r_hip_roll", "r_hip_yaw", "r_hip_pitch", "r_knee", "r_ankle"};
constexpr int kAnkle[2] = {4, 9};  // index of each leg's ankle pitch joint

}  // namespace simb
