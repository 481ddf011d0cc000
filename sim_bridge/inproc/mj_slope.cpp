#include "mj_slope.hpp"

#include <cmath>

namespace rtc_test {

bool tilt_floor(mjModel* m, mjData* d, double slope) {
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  const int sole[2] = {mj_name2id(m, mjOBJ_SITE, "l_sole"), mj_name2id(m, mjOBJ_SITE, "r_sole")};
  const int ankle[2] = {mj_name2id(m, mjOBJ_JOINT, "l_ankle"), mj_name2id(m, mjOBJ_JOINT, "r_ankle")};
  if (floor < 0 || sole[0] < 0 || sole[1] < 0 || ankle[0] < 0 || ankle[1] < 0) return false;
  double* q = m->geom_quat + 4 * floor;
  q[0] = std::cos(-slope / 2), q[1] = 0, q[2] = std::sin(-slope / 2), q[3] = 0;
  m->geom_sameframe[floor] = 0;  // else mj_kinematics ignores geom_quat of the plane
  for (int f = 0; f < 2; ++f) d->qpos[m->jnt_qposadr[ankle[f]]] -= slope;
  mj_kinematics(m, d);
  const double n[3] = {-std::sin(slope), 0, std::cos(slope)};  // plane normal, world
  double dist = 0;
  for (int f = 0; f < 2; ++f) dist += 0.5 * mju_dot3(n, d->site_xpos + 3 * sole[f]);
  d->qpos[2] -= dist / n[2];
  mj_forward(m, d);
  return true;
}

}  // namespace rtc_test
