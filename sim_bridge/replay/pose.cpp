#include "pose.hpp"

#include <cmath>

#include "cosmos_joints.hpp"

namespace simb {

std::string pose_map(const mjModel* m, PoseMap* pm) {
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_FREE) {
      pm->free_adr = m->jnt_qposadr[j];
      break;
    }
  if (pm->free_adr < 0) return "model has no free joint (use models/cosmos.xml)";
  for (int i = 0; i < kNJ; ++i) {
    int j = mj_name2id(m, mjOBJ_JOINT, kJointNames[i]);
    if (j < 0) return std::string("model has no joint '") + kJointNames[i] + "'";
    pm->joint_adr[i] = m->jnt_qposadr[j];
  }
  pm->floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  return "";
}

void set_pose(const mjModel* m, mjData* d, const PoseMap& pm, const double pos[3],
              const double quat[4], const double q[10]) {
  double* p = d->qpos + pm.free_adr;
  for (int k = 0; k < 3; ++k) p[k] = pos[k];
  for (int k = 0; k < 4; ++k) p[3 + k] = quat[k];
  mju_normalize4(p + 3);
  for (int i = 0; i < kNJ; ++i) d->qpos[pm.joint_adr[i]] = q[i];
  mju_zero(d->qvel, m->nv);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_camlight(m, d);
}

void ypr_to_quat(double yaw, double pitch, double roll, double quat[4]) {
  const double qz[4] = {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
  const double qy[4] = {std::cos(pitch / 2), 0, std::sin(pitch / 2), 0};
  const double qx[4] = {std::cos(roll / 2), std::sin(roll / 2), 0, 0};
  double t[4];
  mju_mulQuat(t, qz, qy);
  mju_mulQuat(quat, t, qx);
}

void set_pose_paper(const mjModel* m, mjData* d, const PoseMap& pm, const double q16[16]) {
  double quat[4];
  ypr_to_quat(q16[3], q16[4], q16[5], quat);
  set_pose(m, d, pm, q16, quat, q16 + 6);
}

void set_floor_slope(mjModel* m, PoseMap* pm, double slope) {
  if (pm->floor < 0) return;
  double* q = m->geom_quat + 4 * pm->floor;
  q[0] = std::cos(-slope / 2);
  q[1] = 0;
  q[2] = std::sin(-slope / 2);
  q[3] = 0;
  m->geom_sameframe[pm->floor] = 0;
  pm->slope = slope;
}

}  // namespace simb
