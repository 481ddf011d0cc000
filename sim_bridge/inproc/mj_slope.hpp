// Tilts the in-process MuJoCo floor like sim_bridge --slope does (World::place_on_slope):
// the floor plane turns about y (+ = uphill along +x; gravity stays vertical), the robot
// keeps its torso upright, both ankles pitch by -slope so the soles lie flat on the plane,
// and the torso moves vertically so the sole centres touch it.
#pragma once
#include <mujoco/mujoco.h>

namespace rtc_test {
// Call right after Harness::init (the robot at its stand keyframe). Returns false if the
// model lacks the floor geom or the sole sites.
bool tilt_floor(mjModel* m, mjData* d, double slope_rad);
}  // namespace rtc_test
