// inekf_replay: runs the daemon's velocity input (rtc_velest: InEKF + baseline) over the
// sensor packets of a recorded run (a scenario's run.lcmlog) and compares both with the
// simulator's ground truth of the same ticks. Open loop on closed-loop data: parameter
// choices are compared on identical input (the controller saw the daemon's defaults).
//
//   inekf_replay LOG PREFIX [--window NAME:T0:T1]... [--set name=value]...
//
// Per window (sim seconds): forward (ground-truth heading x) RMS error of the EKF and of
// the baseline, the EKF's mean forward error, and the EKF's velocity ANEES (3 dof, with
// the covariance of the world velocity error of the right-invariant state). Exit 2 with
// one line on stderr on bad arguments or an unreadable log.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

extern "C" {
#include "cosmos_robot_state_t.h"
#include "cosmos_sim_ground_truth_t.h"
#include "rtc_gaitlib.h"
#include "rtc_velest.h"
}

namespace {

struct Window {
  std::string name;
  double t0, t1;
  double se_ekf = 0, se_base = 0, sum_ekf = 0, nees = 0;
  long n = 0, n_nees = 0;
};

uint32_t be32(const unsigned char* p) {
  return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

// Reads LCM's eventlog: the first message of each seq on the two channels.
bool read_log(const char* path, const std::string& prefix,
              std::map<int64_t, cosmos_robot_state_t>* st,
              std::map<int64_t, cosmos_sim_ground_truth_t>* gt) {
  FILE* f = std::fopen(path, "rb");
  if (!f) return false;
  unsigned char h[28];
  std::vector<unsigned char> buf;
  const std::string cs = prefix + "STATE", cg = prefix + "GROUND_TRUTH";
  while (std::fread(h, 1, 28, f) == 28) {
    if (be32(h) != 0xEDA1DA01u) break;
    const uint32_t clen = be32(h + 20), dlen = be32(h + 24);
    std::string ch(clen, '\0');
    buf.resize(dlen);
    if (std::fread(&ch[0], 1, clen, f) != clen || std::fread(buf.data(), 1, dlen, f) != dlen)
      break;  // a truncated tail ends the log
    if (ch == cs) {
      cosmos_robot_state_t m;
      if (cosmos_robot_state_t_decode(buf.data(), 0, (int)dlen, &m) >= 0) st->emplace(m.seq, m);
    } else if (ch == cg) {
      cosmos_sim_ground_truth_t m;
      if (cosmos_sim_ground_truth_t_decode(buf.data(), 0, (int)dlen, &m) >= 0)
        gt->emplace(m.seq, m);
    }
  }
  std::fclose(f);
  return true;
}

bool set_param(rtc_velest_params* p, const char* kv) {
  struct {
    const char* name;
    double* v;
  } t[] = {{"gyro_noise", &p->ekf.gyro_noise},       {"accel_noise", &p->ekf.accel_noise},
           {"contact_noise", &p->ekf.contact_noise}, {"contact_gate", &p->ekf.contact_gate},
           {"gyro_bias_noise", &p->ekf.gyro_bias_noise},
           {"accel_bias_noise", &p->ekf.accel_bias_noise},
           {"f_on", &p->contact.f_on},               {"f_off", &p->contact.f_off},
           {"cutoff_hz", &p->baseline.cutoff_hz},    {"fk_var", &p->fk_var}};
  const char* eq = std::strchr(kv, '=');
  if (!eq) return false;
  const std::string name(kv, eq - kv);
  char* end = nullptr;
  const double v = std::strtod(eq + 1, &end);
  if (end == eq + 1 || *end) return false;
  if (name == "debounce") return p->contact.debounce = (int)v, true;
  if (name == "estimate_bias") return p->ekf.estimate_bias = (int)v, true;
  for (auto& n : t)
    if (name == n.name) return *n.v = v, true;
  return false;
}

// Covariance of e_v = xi_v - [v]x xi_R (world velocity error, right-invariant state).
void vel_cov(const rtc_inekf& f, double S[3][3]) {
  const int R = 3 * RTC_INEKF_BLK_R, V = 3 * RTC_INEKF_BLK_V;
  const double* v = f.v;
  const double K[3][3] = {{0, -v[2], v[1]}, {v[2], 0, -v[0]}, {-v[1], v[0], 0}};
  double G[3][6];  // [ -[v]x  I ] acting on (xi_R, xi_v)
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G[i][j] = -K[i][j], G[i][3 + j] = i == j;
  const int idx[6] = {R, R + 1, R + 2, V, V + 1, V + 2};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) s += G[i][a] * f.P[idx[a]][idx[b]] * G[j][b];
      S[i][j] = s;
    }
}

double mahalanobis3(const double S[3][3], const double e[3]) {
  const double a = S[0][0], b = S[0][1], c = S[0][2], d = S[1][1], e2 = S[1][2], g = S[2][2];
  const double det = a * (d * g - e2 * e2) - b * (b * g - e2 * c) + c * (b * e2 - d * c);
  if (!(det > 0)) return NAN;
  const double inv[3][3] = {{(d * g - e2 * e2) / det, (c * e2 - b * g) / det, (b * e2 - c * d) / det},
                            {(c * e2 - b * g) / det, (a * g - c * c) / det, (b * c - a * e2) / det},
                            {(b * e2 - c * d) / det, (b * c - a * e2) / det, (a * d - b * b) / det}};
  double s = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s += e[i] * inv[i][j] * e[j];
  return s;
}

int usage(const char* why) {
  std::fprintf(stderr, "inekf_replay: %s (usage: inekf_replay LOG PREFIX [--window NAME:T0:T1]... "
                       "[--set name=value]...)\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage("missing LOG or PREFIX");
  rtc_velest_params prm;
  rtc_velest_params_default(&prm);
  std::vector<Window> win;
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--set") && i + 1 < argc) {
      if (!set_param(&prm, argv[++i])) return usage((std::string("bad --set ") + argv[i]).c_str());
    } else if (!std::strcmp(argv[i], "--window") && i + 1 < argc) {
      Window w;
      char name[64];
      if (std::sscanf(argv[++i], "%63[^:]:%lf:%lf", name, &w.t0, &w.t1) != 3 || !(w.t1 > w.t0))
        return usage((std::string("bad --window ") + argv[i]).c_str());
      w.name = name;
      win.push_back(w);
    } else {
      return usage((std::string("bad argument ") + argv[i]).c_str());
    }
  }
  if (win.empty()) win.push_back(Window{"all", 0.0, 1e9});
  std::map<int64_t, cosmos_robot_state_t> st;
  std::map<int64_t, cosmos_sim_ground_truth_t> gt;
  if (!read_log(argv[1], argv[2], &st, &gt) || st.empty() || gt.empty())
    return usage((std::string("no STATE/GROUND_TRUTH for prefix in ") + argv[1]).c_str());
  static rtc_velest e;
  if (rtc_velest_init_with(&e, rtc_robot(), &prm) != 0) return usage("parameters rejected by rtc_velest");
  for (const auto& kv : st) {
    const cosmos_robot_state_t& m = kv.second;
    rtc_sensors s{};
    s.t_us = m.utime;
    std::memcpy(s.q, m.q, sizeof s.q);
    std::memcpy(s.qd, m.qd, sizeof s.qd);
    std::memcpy(s.tau, m.tau, sizeof s.tau);
    std::memcpy(s.imu_quat, m.imu_quat, sizeof s.imu_quat);
    std::memcpy(s.imu_gyro, m.imu_gyro, sizeof s.imu_gyro);
    std::memcpy(s.imu_accel, m.imu_accel, sizeof s.imu_accel);
    std::memcpy(s.ankle_force, m.ankle_force, sizeof s.ankle_force);
    std::memcpy(s.ankle_torque, m.ankle_torque, sizeof s.ankle_torque);
    double v[3];
    if (rtc_velest_step(&e, &s, s.t_us, v) != 0) continue;
    const auto g = gt.find(kv.first);
    if (g == gt.end()) continue;
    const double* q = g->second.base_quat;
    const double yaw = std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
    const double* vt = g->second.base_linvel;
    const double ef = std::cos(yaw) * (v[0] - vt[0]) + std::sin(yaw) * (v[1] - vt[1]);
    const double eb = std::cos(yaw) * (e.v_baseline[0] - vt[0]) + std::sin(yaw) * (e.v_baseline[1] - vt[1]);
    double S[3][3];
    vel_cov(e.f, S);
    const double e3[3] = {v[0] - vt[0], v[1] - vt[1], v[2] - vt[2]};
    const double d2 = mahalanobis3(S, e3);
    for (Window& w : win) {
      if (m.sim_time < w.t0 || m.sim_time >= w.t1) continue;
      w.se_ekf += ef * ef;
      w.se_base += eb * eb;
      w.sum_ekf += ef;
      w.n++;
      if (std::isfinite(d2)) w.nees += d2, w.n_nees++;
    }
  }
  std::printf("window t0-t1 ticks ekf_fwd_rms base_fwd_rms ekf_fwd_mean ekf_vel_anees(dof3) "
              "faults=0x%x gated=%u touchdowns=%u\n",
              e.faults, e.f.counts.gated, e.f.counts.touchdowns);
  for (const Window& w : win) {
    const double n = w.n ? (double)w.n : NAN;
    std::printf("%s %.1f-%.1f %ld %.4f %.4f %+.4f %.3f\n", w.name.c_str(), w.t0, w.t1, w.n,
                std::sqrt(w.se_ekf / n), std::sqrt(w.se_base / n), w.sum_ekf / n,
                w.n_nees ? w.nees / (double)w.n_nees : NAN);
  }
  return 0;
}
