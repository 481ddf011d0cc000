#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace simb {

World::~World() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

std::unique_ptr<World> World::create(const std::string& path, const WorldConfig& cfg,
                                     std::string* err) {
  char msg[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, msg, sizeof msg);
  if (!m) {
    for (char& c : msg)
      if (c == '\n') c = ' ';
    *err = "cannot load model '" + path + "': " + (msg[0] ? msg : "unknown error");
    return nullptr;
  }
  std::unique_ptr<World> w(new World());
  w->m_ = m;
  w->d_ = mj_makeData(m);
  w->cfg_ = cfg;
  w->rng_.seed(cfg.seed);
  if (!w->bind(err)) return nullptr;
  // Energy is needed for the ground truth; it does not change the dynamics.
  m->opt.enableflags |= mjENBL_ENERGY;
  w->apply_mass_scale(cfg.mass_scale);
  w->place_on_slope(cfg.slope_rad);
  // Position/velocity stages (incl. their sensors) for the first published state.
  mj_forward(m, w->d_);
  w->capture_contacts();
  return w;
}

int World::sensor(const char* name, int dim, std::string* err) const {
  int id = mj_name2id(m_, mjOBJ_SENSOR, name);
  if (id < 0 || m_->sensor_dim[id] != dim) {
    if (err->empty()) *err = std::string("model lacks sensor '") + name + "'";
    return 0;
  }
  return m_->sensor_adr[id];
}

bool World::bind(std::string* err) {
  err->clear();
  for (int j = 0; j < kNJ; ++j) {
    int jid = mj_name2id(m_, mjOBJ_JOINT, kJointNames[j]);
    int aid = mj_name2id(m_, mjOBJ_ACTUATOR, kJointNames[j]);
    if (jid < 0 || aid < 0 || m_->jnt_type[jid] != mjJNT_HINGE) {
      *err = std::string("model lacks hinge joint/actuator '") + kJointNames[j] + "'";
      return false;
    }
    qadr_[j] = m_->jnt_qposadr[jid];
    dadr_[j] = m_->jnt_dofadr[jid];
    act_[j] = aid;
    tau_lo_[j] = m_->actuator_ctrllimited[aid] ? m_->actuator_ctrlrange[2 * aid] : -1e9;
    tau_hi_[j] = m_->actuator_ctrllimited[aid] ? m_->actuator_ctrlrange[2 * aid + 1] : 1e9;
    tau_abs_[j] = std::max(std::fabs(tau_lo_[j]), std::fabs(tau_hi_[j]));
    std::string n = kJointNames[j];
    s_q_[j] = sensor(("q_" + n).c_str(), 1, err);
    s_qd_[j] = sensor(("qd_" + n).c_str(), 1, err);
    s_tau_[j] = sensor(("tau_" + n).c_str(), 1, err);
  }
  torso_ = mj_name2id(m_, mjOBJ_BODY, "torso");
  floor_ = mj_name2id(m_, mjOBJ_GEOM, "floor");
  const char* feet[2] = {"l_foot", "r_foot"};
  const char* soles[2] = {"l_sole", "r_sole"};
  for (int f = 0; f < 2; ++f) {
    foot_[f] = mj_name2id(m_, mjOBJ_BODY, feet[f]);
    sole_site_[f] = mj_name2id(m_, mjOBJ_SITE, soles[f]);
  }
  if (torso_ < 0 || floor_ < 0 || foot_[0] < 0 || foot_[1] < 0 || sole_site_[0] < 0 ||
      sole_site_[1] < 0 || m_->jnt_type[0] != mjJNT_FREE) {
    *err = "model lacks the free-jointed torso, the floor geom, the feet or the sole sites";
    return false;
  }
  s_quat_ = sensor("imu_quat", 4, err);
  s_gyro_ = sensor("imu_gyro", 3, err);
  s_acc_ = sensor("imu_accel", 3, err);
  s_fforce_[0] = sensor("l_ankle_force", 3, err);
  s_ftorque_[0] = sensor("l_ankle_torque", 3, err);
  s_fforce_[1] = sensor("r_ankle_force", 3, err);
  s_ftorque_[1] = sensor("r_ankle_torque", 3, err);
  s_linvel_ = sensor("gt_torso_linvel", 3, err);
  s_angvel_ = sensor("gt_torso_angvel", 3, err);
  s_com_ = sensor("gt_com_pos", 3, err);
  s_comvel_ = sensor("gt_com_vel", 3, err);
  int key = mj_name2id(m_, mjOBJ_KEY, "stand");
  if (key < 0 && err->empty()) *err = "model lacks keyframe 'stand'";
  int vmax = mj_name2id(m_, mjOBJ_NUMERIC, "cosmos_qvel_max");
  if (vmax < 0 && err->empty()) *err = "model lacks numeric 'cosmos_qvel_max'";
  if (!err->empty()) return false;
  qvel_max_ = m_->numeric_data[m_->numeric_adr[vmax]];
  mj_resetDataKeyframe(m_, d_, key);
  for (int j = 0; j < kNJ; ++j) stand_q_[j] = d_->qpos[qadr_[j]];
  return true;
}

void World::apply_mass_scale(double s) {
  if (s == 1) return;
  for (int b = 1; b < m_->nbody; ++b) {
    m_->body_mass[b] *= s;
    for (int k = 0; k < 3; ++k) m_->body_inertia[3 * b + k] *= s;
  }
  mj_setConst(m_, d_);  // derived quantities (subtree masses, ...) follow the new masses
  mj_resetDataKeyframe(m_, d_, mj_name2id(m_, mjOBJ_KEY, "stand"));
}

// Tilts the floor plane by `slope` about y (uphill along +x) and stands the robot on it:
// the torso stays upright, both ankles pitch by -slope so the soles lie flat on the plane,
// and the torso moves vertically so the sole centres touch it.
void World::place_on_slope(double slope) {
  double* q = m_->geom_quat + 4 * floor_;
  q[0] = std::cos(-slope / 2);
  q[1] = 0;
  q[2] = std::sin(-slope / 2);
  q[3] = 0;
  // The compiler marked the untilted plane as "same frame as its body", which would make
  // mj_kinematics ignore geom_quat.
  m_->geom_sameframe[floor_] = 0;
  for (int f = 0; f < 2; ++f) d_->qpos[qadr_[kAnkle[f]]] -= slope;
  for (int j = 0; j < kNJ; ++j) stand_q_[j] = d_->qpos[qadr_[j]];
  mj_kinematics(m_, d_);
  const double n[3] = {-std::sin(slope), 0, std::cos(slope)};  // plane normal, world
  double dist = 0;
  for (int f = 0; f < 2; ++f) dist += 0.5 * mju_dot3(n, d_->site_xpos + 3 * sole_site_[f]);
  d_->qpos[2] -= dist / n[2];
}

void World::set_push() {
  double* f = d_->xfrc_applied + 6 * torso_;
  std::memset(f, 0, 6 * sizeof(double));
  for (const Push& p : cfg_.pushes) {
    if (d_->time >= p.t_start && d_->time < p.t_start + p.duration)
      for (int k = 0; k < 3; ++k) f[k] += p.force[k];
  }
}

// tau = tau_ff + kp (q_des - q) + kd (qd_des - qd), clamped to the actuator range, then
// to the Table I speed limit: the motor gives no torque that would carry the joint past
// +-qvel_max within this step. The prediction uses the joint's own diagonal inertia and
// bias force (mj_step1 has just computed qM and qfrc_bias) and ignores coupling; the
// motor never has to brake, so gravity or a push may still take a joint past the limit.
void World::set_ctrl(const cosmos_joint_cmd_t& c) {
  const double dt = m_->opt.timestep;
  for (int j = 0; j < kNJ; ++j) {
    const int dof = dadr_[j];
    const double q = d_->qpos[qadr_[j]], qd = d_->qvel[dof];
    double tau = c.tau_ff[j] + c.kp[j] * (c.q_des[j] - q) + c.kd[j] * (c.qd_des[j] - qd);
    tau = std::min(std::max(tau, tau_lo_[j]), tau_hi_[j]);
    const double mjj = d_->qM[m_->dof_Madr[dof]], bias = d_->qfrc_bias[dof];
    const double hi = std::max(0.0, bias + mjj * (qvel_max_ - qd) / dt);
    const double lo = std::min(0.0, bias - mjj * (qvel_max_ + qd) / dt);
    if (tau > hi || tau < lo) {
      tau = std::min(std::max(tau, lo), hi);
      ++vel_limit_clips_;
    }
    d_->ctrl[act_[j]] = tau;
  }
}

// Each step is split so that the PD law always sees the current q, qd: mj_step1 (position
// and velocity stages) has run for the current state before set_ctrl, then mj_step2 solves
// and integrates, and mj_step1 prepares the next state.
void World::advance(const cosmos_joint_cmd_t& cmd, int substeps) {
  for (int i = 0; i < substeps; ++i) {
    set_ctrl(cmd);
    set_push();
    mj_step2(m_, d_);
    if (i == substeps - 1) capture_contacts();
    mj_step1(m_, d_);
  }
}

// Sums the contact wrenches on each foot (world frame) and their centre of pressure.
void World::capture_contacts() {
  double fn_sum[2] = {0, 0}, p_sum[2][3] = {};
  std::memset(foot_force_, 0, sizeof foot_force_);
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    int b1 = m_->geom_bodyid[c.geom1], b2 = m_->geom_bodyid[c.geom2];
    for (int f = 0; f < 2; ++f) {
      if (b1 != foot_[f] && b2 != foot_[f]) continue;
      double local[6], world[3];
      mj_contactForce(m_, d_, i, local);
      // The frame's rows are the contact axes; the force acts on geom2 along +normal.
      mju_mulMatTVec(world, c.frame, local, 3, 3);
      const double sign = (b2 == foot_[f]) ? 1.0 : -1.0;
      for (int k = 0; k < 3; ++k) {
        foot_force_[f][k] += sign * world[k];
        p_sum[f][k] += local[0] * c.pos[k];
      }
      fn_sum[f] += local[0];
    }
  }
  double all_fn = fn_sum[0] + fn_sum[1];
  for (int k = 0; k < 3; ++k) cop_[k] = 0;
  for (int f = 0; f < 2; ++f) {
    foot_contact_[f] = fn_sum[f] > 0;
    for (int k = 0; k < 3; ++k) {
      foot_cop_[f][k] = foot_contact_[f] ? p_sum[f][k] / fn_sum[f] : 0;
      if (all_fn > 0) cop_[k] += p_sum[f][k] / all_fn;
    }
  }
}

void World::read_state(long long seq, cosmos_robot_state_t* s) {
  const mjtNum* sd = d_->sensordata;
  std::normal_distribution<double> unit(0.0, 1.0);
  s->utime = std::llround(d_->time * 1e6);
  s->seq = seq;
  s->sim_time = d_->time;
  for (int j = 0; j < kNJ; ++j) {
    s->q[j] = sd[s_q_[j]] + cfg_.enc_noise * unit(rng_);
    s->qd[j] = sd[s_qd_[j]] + cfg_.encvel_noise * unit(rng_);
    s->tau[j] = sd[s_tau_[j]];
  }
  for (int k = 0; k < 4; ++k) s->imu_quat[k] = sd[s_quat_ + k];
  for (int k = 0; k < 3; ++k) {
    s->imu_gyro[k] = sd[s_gyro_ + k] + cfg_.gyro_noise * unit(rng_);
    s->imu_accel[k] = sd[s_acc_ + k] + cfg_.accel_noise * unit(rng_);
    for (int f = 0; f < 2; ++f) {
      s->ankle_force[f][k] = sd[s_fforce_[f] + k];
      s->ankle_torque[f][k] = sd[s_ftorque_[f] + k];
    }
  }
}

void World::read_ground_truth(long long seq, cosmos_sim_ground_truth_t* g) const {
  const mjtNum* sd = d_->sensordata;
  g->utime = std::llround(d_->time * 1e6);
  g->seq = seq;
  g->sim_time = d_->time;
  g->slope = cfg_.slope_rad;
  for (int k = 0; k < 4; ++k) g->base_quat[k] = d_->qpos[3 + k];
  for (int k = 0; k < 3; ++k) {
    g->base_pos[k] = d_->qpos[k];
    g->base_linvel[k] = sd[s_linvel_ + k];
    g->base_angvel[k] = sd[s_angvel_ + k];
    g->com_pos[k] = sd[s_com_ + k];
    g->com_vel[k] = sd[s_comvel_ + k];
    g->cop[k] = cop_[k];
    g->push_force[k] = d_->xfrc_applied[6 * torso_ + k];
    for (int f = 0; f < 2; ++f) {
      g->foot_force[f][k] = foot_force_[f][k];
      g->foot_cop[f][k] = foot_cop_[f][k];
      g->foot_pos[f][k] = d_->site_xpos[3 * sole_site_[f] + k];
    }
  }
  for (int j = 0; j < kNJ; ++j) {
    g->q[j] = d_->qpos[qadr_[j]];
    g->qd[j] = d_->qvel[dadr_[j]];
  }
  for (int f = 0; f < 2; ++f) g->foot_contact[f] = foot_contact_[f] ? 1 : 0;
  g->potential_energy = d_->energy[0];
  g->kinetic_energy = d_->energy[1];
}

long long World::warnings(long long per_kind[mjNWARNING]) const {
  long long total = 0;
  for (int i = 0; i < mjNWARNING; ++i) {
    per_kind[i] = d_->warning[i].number;
    total += per_kind[i];
  }
  return total;
}

}  // namespace simb
