#include "bootstrap_gaits.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <memory>

extern "C" {
#include "rtc/kin.h"
}

namespace cosmos {
namespace {

struct Sample {
  double body_x, body_z, swing_x, swing_z;
};

// LIP CoM x relative to the stance sole: symmetric from -L/2 to +L/2 over the step.
double lip_x(double L, double omega, double T, double t) {
  double c = 0.5 * L * (1 + std::cosh(omega * T)) / std::sinh(omega * T);
  return -0.5 * L * std::cosh(omega * t) + c * std::sinh(omega * t);
}

double smoothstep(double s) { return s * s * (3 - 2 * s); }

// Leg joints (hip pitch, knee, ankle) for a sole at `sole` relative to the hip, foot flat.
bool leg_ik(const rtc_leg_geom& g, double sole_x, double sole_z, double* q3) {
  double ankle[2] = {sole_x - g.sole[0], sole_z - g.sole[1]};
  return rtc_leg_ik(&g, ankle, 0.0, q3) == 0;
}

struct Sim {
  const mjModel* m;
  std::unique_ptr<mjData, void (*)(mjData*)> d{nullptr, mj_deleteData};
  int sole_l, sole_r;
};

// Poses the model: left sole at the origin, torso at (bx, hip_y, bz) upright.
void pose(Sim& s, double bx, double bz, const double q[10]) {
  mjData* d = s.d.get();
  mju_zero(d->qpos, s.m->nq);
  mju_zero(d->qvel, s.m->nv);
  d->qpos[0] = bx;
  d->qpos[1] = -s.m->body_pos[3 * 2 + 1];  // left hip over the left sole (y = 0)
  d->qpos[2] = bz;
  d->qpos[3] = 1;
  for (int j = 0; j < 10; ++j) d->qpos[7 + j] = q[j];
  mj_forward(s.m, d);
}

std::string one_sample(Sim& s, const rtc_leg_geom& g, const Sample& x, GaitData* gd) {
  double q[10] = {0};
  if (!leg_ik(g, -x.body_x, -x.body_z, q + 2) ||
      !leg_ik(g, x.swing_x - x.body_x, x.swing_z - x.body_z, q + 7))
    return "bootstrap target out of reach";
  pose(s, x.body_x, x.body_z, q);
  mjData* d = s.d.get();
  const double* sole = d->site_xpos + 3 * s.sole_l;
  std::vector<double> jacp(3 * s.m->nv);
  mj_jacSite(s.m, d, jacp.data(), nullptr, s.sole_l);
  double W = mj_getTotalmass(s.m) * (-s.m->opt.gravity[2]);
  std::array<double, 10> tau{};
  for (int j = 0; j < 10; ++j) tau[j] = d->qfrc_bias[6 + j] - jacp[2 * s.m->nv + 6 + j] * W;
  gd->body_x.push_back(x.body_x);
  gd->body_z.push_back(x.body_z);
  gd->body_pitch.push_back(0);
  gd->swing_x.push_back(x.swing_x);
  gd->swing_z.push_back(x.swing_z);
  gd->swing_pitch.push_back(0);
  gd->com_x.push_back(d->subtree_com[3] - sole[0]);
  gd->com_z.push_back(d->subtree_com[5] - sole[2]);
  gd->swing_y.push_back(d->site_xpos[3 * s.sole_r + 1] - sole[1]);
  gd->com_y.push_back(d->subtree_com[4] - sole[1]);
  std::array<double, 10> qa;
  for (int j = 0; j < 10; ++j) qa[j] = q[j];
  gd->q.push_back(qa);
  gd->tau.push_back(tau);
  return "";
}

// CoM x relative to the torso origin at a given pose: the body is shifted so that the
// CoM (not the torso) follows the LIP profile.
double com_offset(Sim& s, const rtc_leg_geom& g, const Sample& x) {
  double q[10] = {0};
  leg_ik(g, -x.body_x, -x.body_z, q + 2);
  leg_ik(g, x.swing_x - x.body_x, x.swing_z - x.body_z, q + 7);
  pose(s, x.body_x, x.body_z, q);
  return s.d->subtree_com[3] - s.d->qpos[0];
}

std::string one_gait(Sim& s, const rtc_leg_geom& g, const BootstrapOptions& o, double v,
                     GaitData* gd) {
  const double T = o.step_time_s, L = v * T;
  const double omega = std::sqrt(-s.m->opt.gravity[2] / o.body_height_m);
  char name[64];
  std::snprintf(name, sizeof name, "bootstrap_level_%.2f", v);
  gd->name = name;
  gd->target_speed_mps = gd->achieved_speed_mps = v;
  gd->step_time_s = T;
  gd->status = "bootstrap_not_optimised";
  for (int k = 0; k < o.samples; ++k) {
    double sp = (double)k / (o.samples - 1);
    Sample x{0, o.body_height_m, -L + 2 * L * smoothstep(sp),
             o.swing_height_m * std::pow(std::sin(M_PI * sp), 2)};
    double cx = lip_x(L, omega, T, sp * T);
    for (int it = 0; it < 4; ++it) x.body_x = cx - com_offset(s, g, x);
    std::string e = one_sample(s, g, x, gd);
    if (!e.empty()) return e;
  }
  // Joint rates by finite differences in time.
  const int n = o.samples;
  const double dt = T / (n - 1);
  for (int k = 0; k < n; ++k) {
    int a = k > 0 ? k - 1 : k, b = k < n - 1 ? k + 1 : k;
    std::array<double, 10> qd;
    for (int j = 0; j < 10; ++j) qd[j] = (gd->q[b][j] - gd->q[a][j]) / ((b - a) * dt);
    gd->qd.push_back(qd);
  }
  return "";
}

}  // namespace

std::string BootstrapOptions::to_json() const {
  std::string s = "{\"bootstrap\": true, \"speeds_mps\": [";
  char b[64];
  for (size_t i = 0; i < speeds_mps.size(); ++i) {
    std::snprintf(b, sizeof b, "%s%.3f", i ? ", " : "", speeds_mps[i]);
    s += b;
  }
  std::snprintf(b, sizeof b, "], \"step_time_s\": %.3f, ", step_time_s);
  s += b;
  std::snprintf(b, sizeof b, "\"body_height_m\": %.3f, ", body_height_m);
  s += b;
  std::snprintf(b, sizeof b, "\"swing_height_m\": %.3f}", swing_height_m);
  return s + b;
}

std::string make_bootstrap_gaits(const mjModel_* mm, const BootstrapOptions& o,
                                 std::vector<GaitData>* out) {
  const mjModel* m = mm;
  Sim s{m};
  s.d.reset(mj_makeData(m));
  s.sole_l = mj_name2id(m, mjOBJ_SITE, "l_sole");
  s.sole_r = mj_name2id(m, mjOBJ_SITE, "r_sole");
  if (s.sole_l < 0 || s.sole_r < 0 || m->nq != 17) return "model is not cosmos.xml (free joint + 10 hinges)";
  if (o.samples < 2 || !(o.step_time_s > 0)) return "bad bootstrap options";
  // The writer's own parameter export is the single source of the leg geometry: build
  // the same rtc_leg_geom from the model directly.
  rtc_leg_geom g;
  g.l_thigh = std::fabs(m->body_pos[3 * mj_name2id(m, mjOBJ_BODY, "l_shank") + 2]);
  g.l_shank = std::fabs(m->body_pos[3 * mj_name2id(m, mjOBJ_BODY, "l_foot") + 2]);
  const int sl = s.sole_l;
  g.sole[0] = m->site_pos[3 * sl];
  g.sole[1] = m->site_pos[3 * sl + 2];
  for (double v : o.speeds_mps) {
    GaitData gd;
    std::string e = one_gait(s, g, o, v, &gd);
    if (!e.empty()) return e;
    out->push_back(std::move(gd));
  }
  return "";
}

}  // namespace cosmos
