// RobotModel::from_mujoco: the only place that reads MuJoCo. Every number (masses,
// inertias, lengths, axes, armature, limits, gravity) comes from the compiled mjModel.
#include "cosmos/dyn/model.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace cosmos {
namespace dyn {

const char* const kCoordNames[kNv] = {
    "base_x",     "base_y",    "base_z",      "base_yaw", "base_pitch", "base_roll",
    "l_hip_roll", "l_hip_yaw", "l_hip_pitch", "l_knee",   "l_ankle",
    "r_hip_roll", "r_hip_yaw", "r_hip_pitch", "r_knee",   "r_ankle"};
const char* const kSiteNames[kNumSites] = {"l_sole", "r_sole", "l_ankle_ft", "r_ankle_ft", "imu"};

namespace {

Eigen::Vector3d vec3(const mjtNum* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }
Eigen::Matrix3d quat_mat(const mjtNum* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// Where a MuJoCo body's frame sits: welded to link `link` (-1 = world) at (R, p) in that
// link's frame.
struct BodyHost {
  int link = -1;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

// Adds a rigid body (mass, com and inertia about com, in link frame) to a link.
void add_inertia(Link& L, double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& Ic) {
  if (mass <= 0) return;
  const double mt = L.mass + mass;
  const Eigen::Vector3d c = (L.com * L.mass + com * mass) / mt;
  auto shifted = [&c](double mk, const Eigen::Vector3d& ck, const Eigen::Matrix3d& Ik) {
    const Eigen::Vector3d d = ck - c;
    return Eigen::Matrix3d(Ik + mk * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  L.inertia_com = shifted(L.mass, L.com, L.inertia_com) + shifted(mass, com, Ic);
  L.com = c;
  L.mass = mt;
}

bool fail(std::string* err, const std::string& msg) {
  if (err) *err = "cosmos_dyn: " + msg;
  return false;
}

// Checks names, order and types of the 16 coordinates; fills coord_of_joint.
bool check_joints(const mjModel* m, std::vector<int>& coord_of_joint, std::string* err) {
  if (m->nq != kNv || m->nv != kNv || m->njnt != kNv)
    return fail(err, "model has nq=" + std::to_string(m->nq) + " nv=" + std::to_string(m->nv) +
                         " njnt=" + std::to_string(m->njnt) + ", expected 16 (models/cosmos_opt.xml)");
  coord_of_joint.assign(m->njnt, -1);
  for (int i = 0; i < kNv; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, kCoordNames[i]);
    if (j < 0) return fail(err, std::string("model has no joint '") + kCoordNames[i] + "'");
    if (m->jnt_qposadr[j] != i || m->jnt_dofadr[j] != i)
      return fail(err, std::string("joint '") + kCoordNames[i] + "' is not coordinate " + std::to_string(i));
    if (m->jnt_type[j] != mjJNT_SLIDE && m->jnt_type[j] != mjJNT_HINGE)
      return fail(err, std::string("joint '") + kCoordNames[i] + "' is neither slide nor hinge");
    coord_of_joint[j] = i;
  }
  return true;
}

// Fixed part of link i (first joint of its body): parent link and transform from it.
void place_first_joint(const mjModel* m, int b, int j, const std::vector<BodyHost>& host,
                       Link& L) {
  const BodyHost& hp = host[m->body_parentid[b]];
  const Eigen::Matrix3d Rb = quat_mat(m->body_quat + 4 * b);
  L.parent = hp.link;
  L.rot_in_parent = hp.R * Rb;
  L.pos_in_parent = hp.p + hp.R * (vec3(m->body_pos + 3 * b) + Rb * vec3(m->jnt_pos + 3 * j));
}

}  // namespace

bool RobotModel::from_mujoco(const mjModel* m, RobotModel* out, std::string* err) {
  if (!m || !out) return fail(err, "null model");
  std::vector<int> coord;
  if (!check_joints(m, coord, err)) return false;
  RobotModel r;
  std::vector<BodyHost> host(m->nbody);
  for (int b = 1; b < m->nbody; ++b) {  // MuJoCo orders bodies parent first
    const int j0 = m->body_jntadr[b], nj = m->body_jntnum[b];
    if (nj == 0) {  // welded to its parent's host
      const BodyHost& hp = host[m->body_parentid[b]];
      host[b].link = hp.link;
      host[b].R = hp.R * quat_mat(m->body_quat + 4 * b);
      host[b].p = hp.p + hp.R * vec3(m->body_pos + 3 * b);
    } else {
      for (int j = j0; j < j0 + nj; ++j) {
        Link& L = r.links[coord[j]];
        if (j == j0) {
          place_first_joint(m, b, j, host, L);
        } else {  // later joints of one body: same orientation, anchor offset
          L.parent = coord[j - 1];
          L.pos_in_parent = vec3(m->jnt_pos + 3 * j) - vec3(m->jnt_pos + 3 * (j - 1));
        }
        L.type = m->jnt_type[j] == mjJNT_SLIDE ? JointType::kSlide : JointType::kHinge;
        L.axis = vec3(m->jnt_axis + 3 * j).normalized();
        L.q0 = m->qpos0[m->jnt_qposadr[j]];
        L.armature = m->dof_armature[m->jnt_dofadr[j]];
        if (L.parent >= coord[j]) return fail(err, "joint tree is not ordered parent first");
      }
      const int jl = j0 + nj - 1;  // the body's frame, seen from its last joint's link
      host[b].link = coord[jl];
      host[b].p = -vec3(m->jnt_pos + 3 * jl);
    }
    if (host[b].link < 0) continue;  // static body
    const Eigen::Matrix3d Ri = host[b].R * quat_mat(m->body_iquat + 4 * b);
    const Eigen::Matrix3d Ic = Ri * vec3(m->body_inertia + 3 * b).asDiagonal() * Ri.transpose();
    add_inertia(r.links[host[b].link], m->body_mass[b],
                host[b].p + host[b].R * vec3(m->body_ipos + 3 * b), Ic);
    r.total_mass += m->body_mass[b];
  }
  for (int s = 0; s < kNumSites; ++s) {
    const int id = mj_name2id(m, mjOBJ_SITE, kSiteNames[s]);
    if (id < 0) return fail(err, std::string("model has no site '") + kSiteNames[s] + "'");
    const BodyHost& h = host[m->site_bodyid[id]];
    if (h.link < 0) return fail(err, std::string("site '") + kSiteNames[s] + "' is not on the robot");
    r.sites[s].link = h.link;
    r.sites[s].pos = h.p + h.R * vec3(m->site_pos + 3 * id);
    r.sites[s].rot = h.R * quat_mat(m->site_quat + 4 * id);
  }
  r.gravity = vec3(m->opt.gravity);
  const double inf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < m->njnt; ++j) {
    const bool lim = m->jnt_limited[j];
    r.q_lower[coord[j]] = lim ? m->jnt_range[2 * j] : -inf;
    r.q_upper[coord[j]] = lim ? m->jnt_range[2 * j + 1] : inf;
  }
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT) continue;
    const int i = coord[m->actuator_trnid[2 * a]];
    const double g = m->actuator_gear[6 * a];
    const double lo = m->actuator_ctrllimited[a] ? m->actuator_ctrlrange[2 * a] : -inf;
    const double hi = m->actuator_ctrllimited[a] ? m->actuator_ctrlrange[2 * a + 1] : inf;
    r.gear[i] = g;
    r.tau_lower[i] = g >= 0 ? g * lo : g * hi;
    r.tau_upper[i] = g >= 0 ? g * hi : g * lo;
  }
  r.finalize();
  *out = r;
  return true;
}

void RobotModel::finalize() {
  for (Link& L : links) {
    L.rot_identity = L.rot_in_parent == Eigen::Matrix3d::Identity();
    L.pos_zero = L.pos_in_parent.isZero(0.0);
    L.axis_index = -1;
    for (int a = 0; a < 3; ++a)
      if (L.axis == Eigen::Vector3d::Unit(a)) L.axis_index = a;
  }
}

RobotModel RobotModel::from_mujoco(const mjModel* m) {
  RobotModel r;
  std::string err;
  if (!from_mujoco(m, &r, &err)) throw std::invalid_argument(err);
  return r;
}

bool RobotModel::load(const std::string& mjcf_path, RobotModel* out, std::string* err) {
  char buf[1000] = "";
  mjModel* m = mj_loadXML(mjcf_path.c_str(), nullptr, buf, sizeof buf);
  if (!m) return fail(err, "cannot load " + mjcf_path + ": " + buf);
  const bool ok = from_mujoco(m, out, err);
  mj_deleteModel(m);
  return ok;
}

}  // namespace dyn
}  // namespace cosmos
