// Kinematic playback of recorded or optimised motion on the simulator's model
// (models/cosmos.xml: free-jointed torso, floor, "track" camera): poses are set, never
// simulated, so the pictures show exactly the recorded numbers.
#pragma once
#include <mujoco/mujoco.h>

#include <string>

namespace simb {

// Where the free joint and the 10 interface joints (cosmos_joints.hpp order) sit in qpos.
struct PoseMap {
  int free_adr = -1;
  int joint_adr[10] = {};
  int floor = -1;
  double slope = 0;  // floor tilt currently applied
};

// Finds the free joint, the named joints and the floor geom; "" or a one-line error.
std::string pose_map(const mjModel* m, PoseMap* pm);
// Torso position (world), orientation (w x y z) and the 10 joint angles into qpos, then
// the position-dependent quantities (camera, geoms).
void set_pose(const mjModel* m, mjData* d, const PoseMap& pm, const double pos[3],
              const double quat[4], const double q[10]);
// The paper's 16 coordinates (models/cosmos_opt.xml: slides x, y, z, hinges yaw (z),
// pitch (y), roll (x), then the 10 joints) as a free-joint pose.
void set_pose_paper(const mjModel* m, mjData* d, const PoseMap& pm, const double q16[16]);
// Quaternion (w x y z) of R = Rz(yaw) Ry(pitch) Rx(roll), the hinge chain of cosmos_opt.xml.
void ypr_to_quat(double yaw, double pitch, double roll, double quat[4]);
// Tilts the floor plane about y by `slope` rad (+ = uphill along +x), as sim_bridge does.
void set_floor_slope(mjModel* m, PoseMap* pm, double slope);

}  // namespace simb
