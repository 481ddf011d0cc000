#include "gait_compare.hpp"

#include <algorithm>
#include <cmath>

namespace rtc_test {
namespace {
constexpr int kWindow = 4, kN = 51, kLKnee = 3, kRKnee = 8;
constexpr double kSettle = 1.0;

double interp(const std::vector<TickRecord>& r, double t, double TickRecord::*f) {
  size_t lo = 0, hi = r.size() - 1;
  if (t <= r[lo].t) return r[lo].*f;
  if (t >= r[hi].t) return r[hi].*f;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (r[mid].t <= t ? lo : hi) = mid;
  }
  const double a = (t - r[lo].t) / (r[hi].t - r[lo].t);
  return r[lo].*f * (1 - a) + r[hi].*f * a;
}
}  // namespace

void record_ticks(Harness* h, std::vector<TickRecord>* rec) {
  const mjModel* m = h->model();
  const int pos = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "gt_com_pos")];
  const int vel = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "gt_com_vel")];
  const int qd = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "qd_l_knee")];
  const int tau = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "tau_l_knee")];
  h->on_tick = [=](Harness& hh, const rtc_output& o) {
    const mjData* d = hh.data();
    const rtc_controller* c = hh.controller();
    rtc_gait_sample g;
    rtc_gait_sample_pick(c->lib, &c->gg.pick, c->gg.phase, &g);
    rec->push_back({d->time, o.mode, o.stance, d->sensordata[pos + 2], d->sensordata[vel],
                    d->sensordata[qd], d->sensordata[tau], -c->meas.foot[c->gg.stance][2], g.body_z});
  };
}

void trace_ticks(Harness* h, FILE* f) {
  std::fprintf(f, "t,stance,phase,steps,v_lookup,gait_trust,fz_st,fz_sw,g_body_x,g_body_z,"
                  "g_body_pitch,g_swing_x,g_swing_z,g_swing_pitch,height,sw_x,sw_z,pitch");
  const char* jn[5] = {"roll", "yaw", "hip", "knee", "ankle"};
  const char* side[2] = {"st", "sw"};
  for (const char* w : {"q", "qdes", "qd", "qddes", "tau", "gtau", "gq"})
    for (int l = 0; l < 2; ++l)
      for (int k = 0; k < 5; ++k) std::fprintf(f, ",%s_%s_%s", w, side[l], jn[k]);
  std::fprintf(f, "\n");
  auto prev = h->on_tick;
  h->on_tick = [=](Harness& hh, const rtc_output& o) {
    if (prev) prev(hh, o);
    const rtc_controller* c = hh.controller();
    if (o.mode != RTC_MODE_WALK) return;
    rtc_gait_sample g;
    rtc_gait_sample_pick(c->lib, &c->gg.pick, c->gg.phase, &g);
    const int st = c->gg.stance, sw = 1 - st, leg[2] = {st, sw};
    const double* fs = c->meas.foot[st];
    const double* fw = c->meas.foot[sw];
    std::fprintf(f, "%.4f,%d,%.4f,%d,%.4f,%.3f,%.1f,%.1f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f",
                 hh.data()->time, st, c->gg.phase, c->gg.steps, c->gg.v_lookup, c->gait_trust,
                 c->meas.fz[st], c->meas.fz[sw], g.body_x, g.body_z, g.body_pitch, g.swing_x,
                 g.swing_z, g.swing_pitch, -fs[2], fw[0] - fs[0], fw[2] - fs[2], c->meas.rpy[1]);
    const mjData* d = hh.data();  // after the tick's physics steps
    for (int l = 0; l < 2; ++l) for (int k = 0; k < 5; ++k) std::fprintf(f, ",%.5f", d->qpos[7 + 5 * leg[l] + k]);
    for (int l = 0; l < 2; ++l) for (int k = 0; k < 5; ++k) std::fprintf(f, ",%.5f", o.q_des[5 * leg[l] + k]);
    for (int l = 0; l < 2; ++l) for (int k = 0; k < 5; ++k) std::fprintf(f, ",%.4f", d->qvel[6 + 5 * leg[l] + k]);
    for (int l = 0; l < 2; ++l) for (int k = 0; k < 5; ++k) std::fprintf(f, ",%.4f", o.qd_des[5 * leg[l] + k]);
    for (int l = 0; l < 2; ++l) for (int k = 0; k < 5; ++k) std::fprintf(f, ",%.3f", o.tau_ff[5 * leg[l] + k]);
    for (int l = 0; l < 2; ++l)
      for (int k = 0; k < 5; ++k)
        std::fprintf(f, ",%.3f", (st == RTC_RIGHT && k < 2 ? -1.0 : 1.0) * g.tau[5 * l + k]);
    // The gait's own joint angles at this phase (linear between samples, the pick's mix),
    // mirrored for right stance like the targets (roll and yaw change sign).
    const double x = c->gg.phase * (kN - 1);
    const int k0 = std::min(kN - 2, std::max(0, (int)x));
    const double a = std::min(1.0, std::max(0.0, x - k0));
    for (int j = 0; j < RTC_NJ; ++j) {
      double v = 0;
      for (int i = 0; i < c->gg.pick.n; ++i) {
        const rtc_gait* gi = &c->lib->gaits[c->gg.pick.idx[i]];
        v += c->gg.pick.w[i] * (gi->q[k0][j] * (1 - a) + gi->q[k0 + 1][j] * a);
      }
      const double m = (st == RTC_RIGHT && j % 5 < 2) ? -1.0 : 1.0;
      std::fprintf(f, ",%.5f", m * v);
    }
    std::fprintf(f, "\n");
  };
}

GaitCompare compare_to_gait(const rtc_gaitlib* lib, const std::vector<TickRecord>& r, double t0,
                            double t1, double v) {
  GaitCompare out;
  std::vector<std::pair<double, int>> sw;  // (time, new stance) of the walk-mode switches
  for (size_t k = 1; k < r.size(); ++k)
    if (r[k].mode == RTC_MODE_WALK && r[k - 1].mode == RTC_MODE_WALK && r[k].stance != r[k - 1].stance)
      sw.push_back({r[k - 1].t, r[k].stance});  // the tick that switched ended at r[k-1].t
  struct Step { double a, b; int st; };
  std::vector<Step> steps;
  for (size_t k = 0; k + 1 < sw.size(); ++k)
    if (sw[k].first >= t0 + kSettle && sw[k + 1].first <= t1) steps.push_back({sw[k].first, sw[k + 1].first, sw[k].second});
  out.steps = (int)steps.size();
  // The level gait at v as the controller mixes it.
  rtc_gait_pick pick;
  rtc_gait_select(lib->gaits, lib->count, v, 0.0, &pick);
  auto gait = [&](int k, auto field) {
    double s = 0;
    for (int i = 0; i < pick.n; ++i) s += pick.w[i] * field(&lib->gaits[pick.idx[i]], k);
    return s;
  };
  const double T = gait(0, [](const rtc_gait* g, int) { return g->step_time; });
  out.gait_step_time = T;
  double sl = 0, sr = 0;
  int nl = 0, nr = 0;
  for (const Step& s : steps) {
    const double dt = s.b - s.a;
    (s.st == RTC_LEFT ? sl : sr) += dt;
    (s.st == RTC_LEFT ? nl : nr)++;
    out.step_time_dev_max = std::fmax(out.step_time_dev_max, std::fabs(dt - T));
  }
  out.step_time_left = nl ? sl / nl : 0;
  out.step_time_right = nr ? sr / nr : 0;
  size_t first = 0;
  while (first + kWindow <= steps.size() && steps[first].st != RTC_LEFT) ++first;
  if (first + kWindow > steps.size()) return out;
  double e[4] = {0, 0, 0, 0}, zsum = 0;
  int n = 0;
  for (int w = 0; w < kWindow; ++w) {
    const Step& s = steps[first + w];
    out.window_step_times.push_back(s.b - s.a);
    const int knee = s.st == RTC_LEFT ? kLKnee : kRKnee;
    for (int k = 0; k < kN; ++k) {
      const double t = s.a + (s.b - s.a) * k / (kN - 1);
      const int k0 = k == 0 ? 0 : k - 1, k1 = k == kN - 1 ? kN - 1 : k + 1;  // numpy.gradient
      const double vx = (gait(k1, [](const rtc_gait* g, int i) { return g->com_x[i]; }) -
                         gait(k0, [](const rtc_gait* g, int i) { return g->com_x[i]; })) /
                        ((k1 - k0) * T / (kN - 1));
      const double gz = gait(k, [](const rtc_gait* g, int i) { return g->com_z[i]; });
      const double gqd = gait(k, [&](const rtc_gait* g, int i) { return g->qd[i][knee]; });
      const double gtau = gait(k, [&](const rtc_gait* g, int i) { return g->tau[i][knee]; });
      const double d[4] = {interp(r, t, &TickRecord::com_vx) - vx, interp(r, t, &TickRecord::com_z) - gz,
                           interp(r, t, &TickRecord::knee_qd) - gqd, interp(r, t, &TickRecord::knee_tau) - gtau};
      for (int i = 0; i < 4; ++i) e[i] += d[i] * d[i];
      zsum += d[1];
      ++n;
    }
  }
  out.rms_cog_vx = std::sqrt(e[0] / n);
  out.rms_cog_z = std::sqrt(e[1] / n);
  out.rms_knee_qd = std::sqrt(e[2] / n);
  out.rms_knee_tau = std::sqrt(e[3] / n);
  out.mean_cog_z_err = zsum / n;
  double h2 = 0, vs = 0;
  int nh = 0;
  for (const TickRecord& x : r)
    if (!steps.empty() && x.t >= steps.front().a && x.t <= steps.back().b) {
      h2 += (x.height - x.gait_body_z) * (x.height - x.gait_body_z);
      vs += x.com_vx;
      ++nh;
    }
  out.rms_height = nh ? std::sqrt(h2 / nh) : 0;
  out.vx_mean = nh ? vs / nh : 0;
  out.ok = true;
  return out;
}

}  // namespace rtc_test
