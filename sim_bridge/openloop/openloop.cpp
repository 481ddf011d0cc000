#include "openloop.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>

namespace cosmos::openloop {
namespace {

const char* const kCoord[kNq] = {
    "base_x",     "base_y",    "base_z",      "base_yaw", "base_pitch", "base_roll",
    "l_hip_roll", "l_hip_yaw", "l_hip_pitch", "l_knee",   "l_ankle",
    "r_hip_roll", "r_hip_yaw", "r_hip_pitch", "r_knee",   "r_ankle"};
constexpr int kLeg = 6;  // first leg coordinate

bool fail(std::string* err, const std::string& m) {
  if (err) *err = m;
  return false;
}

template <size_t N>
bool read_array(const nlohmann::json& j, const char* key, std::array<double, N>* a) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != N) return false;
  for (size_t i = 0; i < N; ++i) {
    if (!j[key][i].is_number()) return false;
    (*a)[i] = j[key][i].get<double>();
  }
  return true;
}

double dist3(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// Pitch of a rotation R = Rz(yaw) Ry(pitch) Rx(roll), row-major.
double pitch_of(const mjtNum* R) { return std::atan2(-R[6], std::hypot(R[7], R[8])); }

// Angle of the rotation between two row-major rotation matrices, rad.
double rot_angle(const mjtNum* A, const mjtNum* B) {
  double tr = 0;  // trace(A^T B)
  for (int i = 0; i < 9; ++i) tr += A[i] * B[i];
  return std::acos(std::clamp((tr - 1) / 2, -1.0, 1.0));
}

struct ModelDel {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDel {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDel>;
using DataPtr = std::unique_ptr<mjData, DataDel>;

ModelPtr load_model(const std::string& path, std::string* err) {
  char buf[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, buf, sizeof buf);
  if (!m) fail(err, "cannot load model " + path + ": " + buf);
  return ModelPtr(m);
}

// Stance-foot normal force from MuJoCo's contacts of the geom, N.
double normal_force(const mjModel* m, mjData* d, int geom) {
  double fz = 0;
  for (int i = 0; i < d->ncon; ++i) {
    if (d->contact[i].geom1 != geom && d->contact[i].geom2 != geom) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    fz += f[0];
  }
  return fz;
}

}  // namespace

bool load_solution(const std::string& path, Solution* out, std::string* err) {
  std::ifstream in(path);
  if (!in) return fail(err, "cannot read " + path);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    return fail(err, path + ": not JSON (" + std::string(e.what()).substr(0, 80) + ")");
  }
  if (!j.is_object() || !j.contains("nodes") || !j["nodes"].is_array() || j["nodes"].empty())
    return fail(err, path + ": no \"nodes\" array (not an offline_opt trajectory)");
  Solution s;
  s.name = j.value("name", std::string());
  for (const auto& jn : j["nodes"]) {
    Node n;
    if (!jn.is_object() || !jn.contains("step") || !jn["step"].is_number_integer() ||
        !jn.contains("t") || !jn["t"].is_number() || !read_array(jn, "q", &n.q) ||
        !read_array(jn, "qd", &n.qd) || !read_array(jn, "u", &n.u) ||
        !read_array(jn, "lambda", &n.lambda) || !read_array(jn, "com", &n.com) ||
        !read_array(jn, "lsole", &n.lsole) || !read_array(jn, "rsole", &n.rsole) ||
        !read_array(jn, "vcom", &n.vcom) || !read_array(jn, "lsole_v", &n.lsole_v) ||
        !read_array(jn, "rsole_v", &n.rsole_v))
      return fail(err, path + ": a node lacks one of step, t, q, qd, u, lambda, com, vcom, lsole(_v), rsole(_v)");
    n.t = jn["t"].get<double>();
    const int k = jn["step"].get<int>();
    if (k != int(s.steps.size()) - 1) {
      if (k != int(s.steps.size())) return fail(err, path + ": node steps are not 0, 1, 2, ...");
      s.steps.emplace_back();
    }
    s.steps.back().nodes.push_back(n);
  }
  for (Step& st : s.steps) {
    if (st.nodes.size() < 2) return fail(err, path + ": a step has fewer than 2 nodes");
    for (size_t i = 1; i < st.nodes.size(); ++i)
      if (!(st.nodes[i].t > st.nodes[i - 1].t)) return fail(err, path + ": node times not increasing");
    // The stance sole is the one the optimiser keeps still over the step.
    st.left_stance = dist3(st.nodes.front().lsole.data(), st.nodes.back().lsole.data()) <=
                     dist3(st.nodes.front().rsole.data(), st.nodes.back().rsole.data());
  }
  *out = s;
  return true;
}

Sample sample(const Step& st, double t, Interp how) {
  const int n = int(st.nodes.size());
  std::vector<double> w(n, 0.0);
  t = std::clamp(t, st.t0(), st.t1());
  if (how == Interp::kLagrange) {
    for (int k = 0; k < n; ++k) {
      double l = 1;
      for (int i = 0; i < n; ++i)
        if (i != k) l *= (t - st.nodes[i].t) / (st.nodes[k].t - st.nodes[i].t);
      w[k] = l;
    }
  } else {
    int k = 0;
    while (k + 2 < n && t >= st.nodes[k + 1].t) ++k;
    const double a = (t - st.nodes[k].t) / (st.nodes[k + 1].t - st.nodes[k].t);
    if (how == Interp::kZoh) {
      w[a >= 1 ? k + 1 : k] = 1;
    } else {
      w[k] = 1 - a;
      w[k + 1] = a;
    }
  }
  Sample s;
  for (int k = 0; k < n; ++k) {
    const Node& nd = st.nodes[k];
    for (int i = 0; i < kNq; ++i) s.q[i] += w[k] * nd.q[i], s.qd[i] += w[k] * nd.qd[i];
    for (int i = 0; i < kNu; ++i) s.u[i] += w[k] * nd.u[i];
    for (int i = 0; i < 6; ++i) s.lambda[i] += w[k] * nd.lambda[i];
  }
  return s;
}

bool StateMap::init(const mjModel* m, std::string* err) {
  free_ = false;
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_type[j] == mjJNT_FREE) {
      free_ = true;
      base_qadr_ = m->jnt_qposadr[j];
      base_vadr_ = m->jnt_dofadr[j];
    }
  for (int i = free_ ? kLeg : 0; i < kNq; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, kCoord[i]);
    if (j < 0) return fail(err, std::string("model has no joint '") + kCoord[i] + "'");
    qadr_[i] = m->jnt_qposadr[j];
    vadr_[i] = m->jnt_dofadr[j];
  }
  return true;
}

void StateMap::set(const mjModel* m, mjData* d, const std::array<double, kNq>& q,
                   const std::array<double, kNq>& qd) const {
  (void)m;
  for (int i = free_ ? kLeg : 0; i < kNq; ++i) {
    d->qpos[qadr_[i]] = q[i];
    d->qvel[vadr_[i]] = qd[i];
  }
  if (!free_) return;
  const double y = q[3], p = q[4], r = q[5];
  // R = Rz(yaw) Ry(pitch) Rx(roll) is the quaternion qz qy qx (cosmos_dyn's convention).
  const mjtNum qz[4] = {std::cos(y / 2), 0, 0, std::sin(y / 2)};
  const mjtNum qy[4] = {std::cos(p / 2), 0, std::sin(p / 2), 0};
  const mjtNum qx[4] = {std::cos(r / 2), std::sin(r / 2), 0, 0};
  mjtNum qzy[4], quat[4];
  mju_mulQuat(qzy, qz, qy);
  mju_mulQuat(quat, qzy, qx);
  for (int i = 0; i < 3; ++i) d->qpos[base_qadr_ + i] = q[i];
  for (int i = 0; i < 4; ++i) d->qpos[base_qadr_ + 3 + i] = quat[i];
  // Euler rates to the world angular velocity, then into the body frame (free joint).
  const double w[3] = {
      -std::sin(y) * qd[4] + std::cos(y) * std::cos(p) * qd[5],
      std::cos(y) * qd[4] + std::sin(y) * std::cos(p) * qd[5],
      qd[3] - std::sin(p) * qd[5]};
  mjtNum R[9];
  mju_quat2Mat(R, quat);
  for (int i = 0; i < 3; ++i) {
    d->qvel[base_vadr_ + i] = qd[i];
    d->qvel[base_vadr_ + 3 + i] = R[i] * w[0] + R[3 + i] * w[1] + R[6 + i] * w[2];
  }
}

bool replay(const Solution& sol, const Options& o, Result* out, std::string* err) {
  if (o.start_step < 0 || o.start_step >= int(sol.steps.size()))
    return fail(err, "--step " + std::to_string(o.start_step) + ": the solution has " +
                         std::to_string(sol.steps.size()) + " steps");
  ModelPtr ms = load_model(o.sim_model, err);
  if (!ms) return false;
  ModelPtr mr = load_model(o.opt_model, err);
  if (!mr) return false;
  mjModel* m = ms.get();
  if (m->nu != kNu) return fail(err, o.sim_model + ": expected 10 actuators");
  StateMap sm, rm;
  if (!sm.init(m, err) || !rm.init(mr.get(), err)) return false;
  if (rm.free_base()) return fail(err, o.opt_model + ": the reference model needs the slide+hinge torso");

  // Overrides, each one variant of the measurement.
  if (o.timestep > 0) m->opt.timestep = o.timestep;
  if (o.integrator >= 0) m->opt.integrator = o.integrator;
  if (o.cone >= 0) m->opt.cone = o.cone;
  if (o.impratio > 0) m->opt.impratio = o.impratio;
  if (o.noslip >= 0) m->opt.noslip_iterations = o.noslip;
  for (int g = 0; g < m->ngeom; ++g) {
    for (size_t k = 0; k < o.solref.size() && k < mjNREF; ++k) m->geom_solref[mjNREF * g + k] = o.solref[k];
    for (size_t k = 0; k < o.solimp.size() && k < mjNIMP; ++k) m->geom_solimp[mjNIMP * g + k] = o.solimp[k];
    if (o.friction >= 0) m->geom_friction[3 * g] = o.friction;
  }
  for (int i = kLeg; i < kNq; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, kCoord[i]);
    if (o.armature >= 0) m->dof_armature[m->jnt_dofadr[j]] = o.armature;
    if (o.damping >= 0) m->dof_damping[m->jnt_dofadr[j]] = o.damping;
  }
  if (o.wrench) m->opt.disableflags |= mjDSBL_CONTACT;
  if (o.sole_scale > 0)
    for (const char* name : {"l_sole", "r_sole"}) {
      const int g = mj_name2id(m, mjOBJ_GEOM, name);
      if (g < 0 || m->geom_type[g] != mjGEOM_BOX) return fail(err, "--sole-scale: no box geom " + std::string(name));
      m->geom_size[3 * g] *= o.sole_scale;
      m->geom_size[3 * g + 1] *= o.sole_scale;
      m->geom_rbound[g] = mju_norm3(m->geom_size + 3 * g);  // broadphase bound of a box
    }

  int act[kNu];
  for (int a = 0; a < kNu; ++a) {
    act[a] = mj_name2id(m, mjOBJ_ACTUATOR, kCoord[kLeg + a]);
    if (act[a] < 0) return fail(err, o.sim_model + ": no actuator '" + std::string(kCoord[kLeg + a]) + "'");
  }
  const int site_s[2] = {mj_name2id(m, mjOBJ_SITE, "l_sole"), mj_name2id(m, mjOBJ_SITE, "r_sole")};
  const int site_r[2] = {mj_name2id(mr.get(), mjOBJ_SITE, "l_sole"), mj_name2id(mr.get(), mjOBJ_SITE, "r_sole")};
  const int geom_s[2] = {mj_name2id(m, mjOBJ_GEOM, "l_sole"), mj_name2id(m, mjOBJ_GEOM, "r_sole")};
  const int torso_s = mj_name2id(m, mjOBJ_BODY, "torso"), torso_r = mj_name2id(mr.get(), mjOBJ_BODY, "torso");
  if (std::min({site_s[0], site_s[1], site_r[0], site_r[1], geom_s[0], geom_s[1], torso_s, torso_r}) < 0)
    return fail(err, "models need sites, geoms l_sole/r_sole and the body torso");

  DataPtr dp(mj_makeData(m)), rp(mj_makeData(mr.get()));
  mjData* d = dp.get();
  mjData* dr = rp.get();
  const int last = std::min(int(sol.steps.size()) - 1, o.start_step + std::max(0, o.steps_beyond));
  const double T0 = sol.steps[o.start_step].t0(), T1 = sol.steps[last].t1();
  const double h = m->opt.timestep;
  const Node& n0 = sol.steps[o.start_step].nodes.front();
  sm.set(m, d, n0.q, n0.qd);
  d->time = 0;

  Result r;
  r.step_end_t = sol.steps[o.start_step].t1() - T0;
  const int n_total = int(std::lround((T1 - T0) / h));
  const int n_step_end = int(std::lround(r.step_end_t / h));
  const int every = std::max(1, int(std::lround(o.print_every / h)));
  int s = o.start_step;
  for (int n = 0; n <= n_total; ++n) {
    const double t = T0 + n * h;
    // The node at a step's end is the pre-impact state: that step's; the next starts after.
    while (s < last && t > sol.steps[s].t1() + 0.5 * h) ++s;
    const Step& st = sol.steps[s];
    const int stance = st.left_stance ? 0 : 1, swing = 1 - stance;
    const Sample ref = sample(st, t, Interp::kLagrange);
    const Sample cmd = sample(st, t, o.torque);
    rm.set(mr.get(), dr, ref.q, ref.qd);
    mj_kinematics(mr.get(), dr);
    mj_comPos(mr.get(), dr);
    mj_forward(m, d);

    Row row;
    row.t = n * h;
    row.step = s;
    const double* cs = d->subtree_com + 3 * torso_s;
    const double* cr = dr->subtree_com + 3 * torso_r;
    row.com_err = dist3(cs, cr);
    row.com_dx = cs[0] - cr[0];
    row.com_dy = cs[1] - cr[1];
    row.com_dz = cs[2] - cr[2];
    row.pitch_err = pitch_of(d->xmat + 9 * torso_s) - ref.q[4];
    double sq = 0;
    for (int i = kLeg; i < kNq; ++i) {
      const double e = d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, kCoord[i])]] - ref.q[i];
      sq += e * e;
    }
    row.q_rms = std::sqrt(sq / kNu);
    const double* ps = d->site_xpos + 3 * site_s[stance];
    const double* pr = dr->site_xpos + 3 * site_r[stance];
    row.slip = std::hypot(ps[0] - pr[0], ps[1] - pr[1]);
    row.sink = ps[2] - pr[2];
    row.rot = rot_angle(d->site_xmat + 9 * site_s[stance], dr->site_xmat + 9 * site_r[stance]);
    row.swing_dz = d->site_xpos[3 * site_s[swing] + 2] - dr->site_xpos[3 * site_r[swing] + 2];
    row.fz_sim = o.wrench ? ref.lambda[2] : normal_force(m, d, geom_s[stance]);
    row.fz_opt = ref.lambda[2];
    if (n == 0) {
      r.t0_com_err = dist3(cs, n0.com.data());
      r.t0_stance_err = dist3(ps, (stance == 0 ? n0.lsole : n0.rsole).data());
      r.t0_swing_err = dist3(d->site_xpos + 3 * site_s[swing], (swing == 0 ? n0.lsole : n0.rsole).data());
      r.t0_stance_tilt = std::acos(std::clamp(d->site_xmat[9 * site_s[stance] + 8], -1.0, 1.0));
      // Velocities check the free joint's body-frame angular velocity as well.
      mj_subtreeVel(m, d);
      r.t0_vcom_err = dist3(d->subtree_linvel + 3 * torso_s, n0.vcom.data());
      mjtNum v6[6];
      mj_objectVelocity(m, d, mjOBJ_SITE, site_s[swing], v6, 0);
      r.t0_swing_vel_err = dist3(v6 + 3, (swing == 0 ? n0.lsole_v : n0.rsole_v).data());
    }
    if (r.t_1cm < 0 && row.com_err >= 0.01) r.t_1cm = row.t;
    if (r.t_5cm < 0 && row.com_err >= 0.05) r.t_5cm = row.t;
    if (n % every == 0 || n == n_step_end || n == n_total) r.rows.push_back(row);
    if (n == n_step_end) r.at_step_end = row;
    if (n == n_total) break;

    for (int a = 0; a < kNu; ++a) d->ctrl[act[a]] = cmd.u[a];
    if (o.wrench) {  // the stance wrench (at the sole site) moved to the foot's CoM
      const int b = m->site_bodyid[site_s[stance]];
      const double* c = d->xipos + 3 * b;
      const double rr[3] = {ps[0] - c[0], ps[1] - c[1], ps[2] - c[2]};
      const double* f = ref.lambda.data();
      mju_zero(d->xfrc_applied, 6 * m->nbody);
      double* x = d->xfrc_applied + 6 * b;
      for (int i = 0; i < 3; ++i) x[i] = f[i];
      x[3] = f[3] + rr[1] * f[2] - rr[2] * f[1];
      x[4] = f[4] + rr[2] * f[0] - rr[0] * f[2];
      x[5] = f[5] + rr[0] * f[1] - rr[1] * f[0];
    }
    mj_step(m, d);
    ++r.sim_steps;
    if (d->warning[mjWARN_BADQACC].number > 0) break;  // MuJoCo reset the state: diverged
  }
  *out = r;
  return true;
}

}  // namespace cosmos::openloop
