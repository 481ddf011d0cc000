#include "mj_harness.hpp"

#include <cmath>
#include <cstdio>

namespace rtc_test {

int Harness::sensor_adr(const char* name) {
  int id = mj_name2id(m_, mjOBJ_SENSOR, name);
  return id < 0 ? -1 : m_->sensor_adr[id];
}

std::string Harness::init(const std::string& path, const rtc_params& p) {
  char err[1000] = "";
  m_ = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  if (!m_) return std::string("cannot load model: ") + err;
  d_ = mj_makeData(m_);
  int key = mj_name2id(m_, mjOBJ_KEY, "stand");
  if (key >= 0) mj_resetDataKeyframe(m_, d_, key);
  mj_forward(m_, d_);
  adr_q_ = sensor_adr("q_l_hip_roll");
  adr_qd_ = sensor_adr("qd_l_hip_roll");
  adr_tau_ = sensor_adr("tau_l_hip_roll");
  adr_quat_ = sensor_adr("imu_quat");
  adr_gyro_ = sensor_adr("imu_gyro");
  adr_acc_ = sensor_adr("imu_accel");
  adr_f_[0] = sensor_adr("l_ankle_force");
  adr_f_[1] = sensor_adr("r_ankle_force");
  adr_t_[0] = sensor_adr("l_ankle_torque");
  adr_t_[1] = sensor_adr("r_ankle_torque");
  adr_v_ = sensor_adr("gt_torso_linvel");
  adr_pos_ = sensor_adr("gt_torso_pos");
  if (adr_q_ < 0 || adr_f_[1] < 0 || adr_v_ < 0) return "model lacks the expected sensors";
  if (rtc_init(&ctl_, rtc_robot(), rtc_gaitlib_default(), &p) != 0) return "rtc_init failed";
  if (rtc_velest_init(&est_, rtc_robot()) != 0) return "rtc_velest_init failed";
  return "";
}

Harness::~Harness() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void Harness::read_sensors(rtc_sensors* s) {
  const mjtNum* sd = d_->sensordata;
  s->t_us = (int64_t)std::llround(d_->time * 1e6);
  for (int j = 0; j < RTC_NJ; ++j) {
    s->q[j] = sd[adr_q_ + j];
    s->qd[j] = sd[adr_qd_ + j];
    s->tau[j] = sd[adr_tau_ + j];
  }
  for (int i = 0; i < 4; ++i) s->imu_quat[i] = sd[adr_quat_ + i];
  for (int i = 0; i < 3; ++i) {
    s->imu_gyro[i] = sd[adr_gyro_ + i];
    s->imu_accel[i] = sd[adr_acc_ + i];
    s->v_world[i] = sd[adr_v_ + i];  // ground-truth velocity stands in for the estimator
    for (int l = 0; l < 2; ++l) {
      s->ankle_force[l][i] = sd[adr_f_[l] + i];
      s->ankle_torque[l][i] = sd[adr_t_[l] + i];
    }
  }
  if (!use_estimator && !shadow_estimator) return;
  double v[3];
  rtc_velest_step(&est_, s, s->t_us, v);
  const double ex = v[0] - s->v_world[0], ey = v[1] - s->v_world[1];
  v_err_max = std::fmax(v_err_max, std::sqrt(ex * ex + ey * ey));
  v_err_sum2 += ex * ex + ey * ey;
  v_err_n++;
  if (use_estimator)
    for (int i = 0; i < 3; ++i) s->v_world[i] = v[i];
}

// MIT-style joint command, evaluated every physics step like a motor driver would.
void Harness::apply(const rtc_output& o) {
  for (int j = 0; j < RTC_NJ; ++j) {
    double q = d_->qpos[7 + j], qd = d_->qvel[6 + j];
    double t = o.tau_ff[j] + o.kp[j] * (o.q_des[j] - q) + o.kd[j] * (o.qd_des[j] - qd);
    d_->ctrl[j] = std::fmax(-200.0, std::fmin(200.0, t));
  }
}

static uint64_t fnv1a(uint64_t h, const void* p, size_t n) {
  const unsigned char* b = static_cast<const unsigned char*>(p);
  for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

// Field by field: the struct's padding bytes are not part of the command.
void Harness::add_to_digest(const rtc_output& o) {
  const double* arrays[] = {o.tau_ff, o.q_des, o.qd_des, o.kp, o.kd};
  for (const double* a : arrays) digest = fnv1a(digest, a, RTC_NJ * sizeof(double));
  const int32_t ints[] = {o.mode, (int32_t)o.faults, o.stance, o.contact[0], o.contact[1]};
  digest = fnv1a(digest, ints, sizeof ints);
  digest = fnv1a(digest, &o.phase, sizeof o.phase);
  digest = fnv1a(digest, &o.step_time, sizeof o.step_time);
}

static double profile_at(const Phase& ph, double t) {
  if (ph.profile.empty()) return ph.v_target;
  if (t <= ph.profile.front().first) return ph.profile.front().second;
  for (size_t i = 1; i < ph.profile.size(); ++i)
    if (t <= ph.profile[i].first) {
      const auto& a = ph.profile[i - 1];
      const auto& b = ph.profile[i];
      return a.second + (b.second - a.second) * (t - a.first) / (b.first - a.first);
    }
  return ph.profile.back().second;
}

static double torso_rp(const mjData* d, int which) {
  double w = d->qpos[3], x = d->qpos[4], y = d->qpos[5], z = d->qpos[6];
  if (which == 0) return std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  double sp = 2 * (w * y - z * x);
  return std::asin(std::fmax(-1.0, std::fmin(1.0, sp)));
}

static double body_pitch(const mjModel* m, const mjData* d, const char* name) {
  const mjtNum* R = d->xmat + 9 * mj_name2id(m, mjOBJ_BODY, name);
  return std::asin(std::fmax(-1.0, std::fmin(1.0, -R[6])));
}

static double body_yaw(const mjModel* m, const mjData* d, const char* name) {
  const mjtNum* R = d->xmat + 9 * mj_name2id(m, mjOBJ_BODY, name);
  return std::atan2(R[3], R[0]);
}

void Harness::run(const std::vector<Phase>& phases, std::vector<Stats>* out,
                  const std::string& csv) {
  FILE* f = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
  if (f) std::fprintf(f, "t,mode,faults,stance,phase,x,y,z,roll,pitch,yaw,vx,vy,fzl,fzr,steps,footly,footry,comy,footlx,footrx,comx,lfp,rfp,e_hp,e_kn,e_an,t_hp,t_kn,t_an,t_sw_hp,v_cmd,v_int,v_lookup,v_filt,gait_T,slope_est,lfyaw,rfyaw,gait_trust\n");
  const int sub = (int)std::lround(ctl_.p.dt / m_->opt.timestep);
  rtc_sensors s{};
  rtc_output o{};
  for (const Phase& ph : phases) {
    Stats st;
    rtc_request r{ph.mode, ph.v_target, 0.0};
    const int n = (int)std::lround(ph.duration / ctl_.p.dt);
    const int steps0 = ctl_.gg.steps;
    double vx_sum = 0, x_sum = 0, z_sum = 0;
    std::vector<double> vwin(1000, 0.0), rwin(1000, 0.0);
    double vwin_sum = 0, rwin_sum = 0;
    for (int k = 0; k < n; ++k) {
      r.v_target = profile_at(ph, k * ctl_.p.dt);
      read_sensors(&s);
      const int prev_steps = ctl_.gg.steps;
      const double prev_phase = ctl_.gg.phase;
      const uint32_t faults_before = ctl_.faults;
      rtc_step(&ctl_, &r, &s, s.t_us, &o);
      add_to_digest(o);
      if (verbose && (ctl_.faults & ~faults_before)) {
        std::fprintf(stderr, "t=%.3f new faults 0x%x stance %d phase %.2f q:", d_->time,
                     ctl_.faults & ~faults_before, ctl_.gg.stance, ctl_.gg.phase);
        for (int j = 0; j < RTC_NJ; ++j) std::fprintf(stderr, " %+.3f", s.q[j]);
        std::fprintf(stderr, "\n");
      }
      if (ctl_.gg.steps != prev_steps && prev_phase + ctl_.p.dt / ctl_.gg.step_time < 1.0)
        st.touchdowns++;
      const double tp = k * ctl_.p.dt;
      const bool pushing = tp >= ph.push_at && tp < ph.push_at + ph.push_for;
      for (int i = 0; i < 3; ++i) d_->xfrc_applied[6 + i] = pushing ? ph.push[i] : 0.0;
      for (int i = 0; i < sub; ++i) {
        apply(o);
        mj_step(m_, d_);
      }
      if (on_tick) on_tick(*this, o);
      const double z = d_->qpos[2], rl = torso_rp(d_, 0), pt = torso_rp(d_, 1);
      st.z_min = std::fmin(st.z_min, z), st.z_max = std::fmax(st.z_max, z);
      st.roll_min = std::fmin(st.roll_min, rl), st.roll_max = std::fmax(st.roll_max, rl);
      st.pitch_min = std::fmin(st.pitch_min, pt), st.pitch_max = std::fmax(st.pitch_max, pt);
      // Down: the torso low, or tipped over. An e-stopped robot damps down and can come
      // to rest sitting on its folded legs, torso origin above 0.35 m but rolled over.
      if (z < 0.35 || std::fabs(rl) > 1.0 || std::fabs(pt) > 1.0) st.fell = true;
      vx_sum += d_->qvel[0];
      x_sum += d_->qpos[0];
      z_sum += z;
      vwin_sum += d_->qvel[0] - vwin[k % 1000];
      vwin[k % 1000] = d_->qvel[0];
      rwin_sum += r.v_target - rwin[k % 1000];
      rwin[k % 1000] = r.v_target;
      if (k >= 2000) st.vx_err_max = std::fmax(st.vx_err_max, std::fabs(vwin_sum - rwin_sum) / 1000);
      if (f && k % 10 == 0)
        std::fprintf(f, "%.3f,%d,%u,%d,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.1f,%.1f,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.1f,%.1f,%.1f,%.1f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f,%.4f,%.4f,%.3f\n",
                     d_->time, o.mode, o.faults, o.stance, o.phase, d_->qpos[0], d_->qpos[1], z,
                     rl, pt, ctl_.meas.rpy[2], d_->qvel[0], d_->qvel[1], ctl_.meas.fz[0], ctl_.meas.fz[1],
                     ctl_.gg.steps, ctl_.meas.foot[0][1], ctl_.meas.foot[1][1], ctl_.meas.com[1],
                     ctl_.meas.foot[0][0], ctl_.meas.foot[1][0], ctl_.meas.com[0],
                     body_pitch(m_, d_, "l_foot"), body_pitch(m_, d_, "r_foot"),
                     o.q_des[5 * o.stance + 2] - s.q[5 * o.stance + 2],
                     o.q_des[5 * o.stance + 3] - s.q[5 * o.stance + 3],
                     o.q_des[5 * o.stance + 4] - s.q[5 * o.stance + 4], o.tau_ff[5 * o.stance + 2],
                     o.tau_ff[5 * o.stance + 3], o.tau_ff[5 * o.stance + 4],
                     o.tau_ff[5 * (1 - o.stance) + 2], ctl_.v_cmd, ctl_.v_int, ctl_.gg.v_lookup,
                     ctl_.v_filt[0], ctl_.gg.step_time, ctl_.slope.est,
                     body_yaw(m_, d_, "l_foot"), body_yaw(m_, d_, "r_foot"), ctl_.gait_trust);
    }
    st.steps = ctl_.gg.steps - steps0;
    st.faults = ctl_.faults;
    st.final_mode = ctl_.mode;
    st.x_final = d_->qpos[0];
    st.y_final = d_->qpos[1];
    st.yaw_final = ctl_.meas.rpy[2];
    st.vx_mean = n ? vx_sum / n : 0;
    st.x_mean = n ? x_sum / n : 0;
    st.z_mean = n ? z_sum / n : 0;
    st.sim_time = d_->time;
    out->push_back(st);
  }
  if (f) std::fclose(f);
}

}  // namespace rtc_test
