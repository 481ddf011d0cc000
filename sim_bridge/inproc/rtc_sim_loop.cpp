// rtc_sim_loop: runs the in-process closed loop (MuJoCo + rtc_core) and prints the
// stats per phase. For tuning: --set name=value overrides a gain (names: see table).
//   rtc_sim_loop [--stand 10] [--step 10] [--walk 0] [--v 0.2] [--slope DEG] [--csv log.csv]
//                [--set k=v]...
//   --case1: scenarios/level_walk.json's stand and velocity profile instead of the phases
//   --walk05: scenarios/variants/walk05_base.json's, --push-x/--push-y (N, 0.1 s) at its 10 s
//   --digest: a hash of every tick's command, for bit-exact comparison of two runs
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <string>

#include "gait_compare.hpp"
#include "mj_harness.hpp"
#include "mj_slope.hpp"

namespace {
struct Named {
  const char* name;
  double* v;
};

bool set_param(rtc_params* p, const char* kv) {
  const Named t[] = {{"kp0", &p->kp[0]}, {"kp1", &p->kp[1]}, {"kp2", &p->kp[2]},
                     {"kp3", &p->kp[3]}, {"kp4", &p->kp[4]}, {"kd0", &p->kd[0]},
                     {"kd1", &p->kd[1]}, {"kd2", &p->kd[2]}, {"kd3", &p->kd[3]},
                     {"kd4", &p->kd[4]}, {"swing_scale", &p->kp_swing_scale},
                     {"kp_roll", &p->kp_att[0]}, {"kp_pitch", &p->kp_att[1]},
                     {"kp_yaw", &p->kp_att[2]}, {"kd_roll", &p->kd_att[0]},
                     {"kd_pitch", &p->kd_att[1]}, {"kd_yaw", &p->kd_att[2]},
                     {"stand_height", &p->stand_height}, {"stand_com_x", &p->stand_com_x},
                     {"q_target_margin", &p->q_target_margin},
                     {"fz_td", &p->fz_touchdown}, {"min_phase_td", &p->min_phase_touchdown},
                     {"step_width", &p->step_width}, {"k_lat_v", &p->k_lat_v},
                     {"k_lat_y", &p->k_lat_y}, {"k_sole_level", &p->k_sole_level}, {"k_swing_ground", &p->k_swing_ground}, {"k_lat_gait", &p->k_lat_gait}, {"lat_y_max", &p->lat_y_max}, {"k_fp_v", &p->k_fp_v},
                     {"k_v_gait", &p->k_v_gait}, {"k_v_int", &p->k_v_int}, {"k_fp_v_off", &p->k_fp_v_off},
                     {"shift_time", &p->shift_time}, {"shift_y", &p->shift_y},
                     {"blend_time", &p->blend_time}, {"support_blend", &p->support_blend_time},
                     {"tilt_estop", &p->tilt_estop}, {"v_accel", &p->v_accel_max}, {"v_tc", &p->v_filter_tc},
                     {"walk_height_max", &p->walk_height_max}, {"trust_v0", &p->trust_v0},
                     {"trust_v1", &p->trust_v1}, {"trust_recover", &p->trust_recover_time},
                     {"trust_drop", &p->trust_drop_time},
                     {"trust_pose_drop", &p->trust_pose_drop_time}};
  const char* eq = std::strchr(kv, '=');
  if (!eq) return false;
  std::string name(kv, eq - kv);
  if (name == "ff") {
    p->use_gait_tau_ff = std::atoi(eq + 1);
    return true;
  }
  for (const Named& n : t)
    if (name == n.name) {
      *n.v = std::atof(eq + 1);
      return true;
    }
  return false;
}

void print(const char* what, const rtc_test::Stats& s) {
  std::printf("%-6s t=%5.1f z=[%.3f %.3f] roll=[%+.3f %+.3f] pitch=[%+.3f %+.3f] steps=%d "
              "touchdowns=%d x=%+.3f y=%+.3f yaw=%+.3f vx_mean=%+.3f vx_err_max=%.3f mode=%d faults=0x%x%s\n",
              what, s.sim_time, s.z_min, s.z_max, s.roll_min, s.roll_max, s.pitch_min,
              s.pitch_max, s.steps, s.touchdowns, s.x_final, s.y_final, s.yaw_final, s.vx_mean, s.vx_err_max,
              s.final_mode, s.faults, s.fell ? " FELL" : "");
}
}  // namespace

int main(int argc, char** argv) {
  double stand = 10, step = 10, walk = 0, v = 0.2;
  std::string csv, trace;
  bool use_est = false, shadow = false, case1 = false, walk05 = false, digest = false;
  double push[3] = {0, 0, 0};  // N for 0.1 s, push_at s into stepping in place
  double push_at = -1;  // unset: 5 s into stepping in place; with --walk05 10 s of scenario time
  double mass_scale = 1.0;     // the simulated robot's masses vs the controller's model
  double slope_deg = 0;        // floor tilt about y, + = uphill along +x (as sim_bridge --slope)
  double solref_tc = 0;        // > 0: every geom's contact time constant, s (damping ratio 1)
  double timestep = 0;         // > 0: MuJoCo's step, s (a divisor of the 1 ms tick)
  rtc_params p;
  rtc_params_default(&p);
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--stand") && has) stand = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--step") && has) step = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--walk") && has) walk = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--v") && has) v = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--csv") && has) csv = argv[++i];
    else if (!std::strcmp(argv[i], "--trace") && has) trace = argv[++i];
    else if (!std::strcmp(argv[i], "--estimator")) use_est = true;
    else if (!std::strcmp(argv[i], "--case1")) case1 = true;
    else if (!std::strcmp(argv[i], "--walk05")) walk05 = true;
    else if (!std::strcmp(argv[i], "--push-x") && has) push[0] = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--mass-scale") && has) mass_scale = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--slope") && has) slope_deg = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--solref") && has) solref_tc = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--timestep") && has) timestep = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--push-y") && has) push[1] = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--push-at") && has) {
      push_at = std::atof(argv[++i]);
      if (!(push_at >= 0 && push_at < 1e3)) {
        std::fprintf(stderr, "rtc_sim_loop: --push-at must be a time in [0, 1000) s\n");
        return 2;
      }
    }
    else if (!std::strcmp(argv[i], "--estimator-shadow")) shadow = true;
    else if (!std::strcmp(argv[i], "--digest")) digest = true;
    else if (!std::strcmp(argv[i], "--set") && has && set_param(&p, argv[i + 1])) ++i;
    else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::puts("usage: rtc_sim_loop [--stand S] [--step S] [--walk S] [--v M_S] [--csv FILE] [--estimator]\n"
                "  [--estimator-shadow] [--case1] [--push-x N] [--push-y N] [--push-at S] [--mass-scale K]\n"
                "  [--slope DEG] [--solref TC] [--timestep S] [--set NAME=VALUE] [--digest] [--trace FILE]\n"
                "  (rtc_core + MuJoCo in one process, lockstep)\n"
                "  --push-at: seconds into stepping in place (default 5); with --walk05, seconds of\n"
                "    scenario time (default 10, after the 1 s stand)\n"
                "  --digest: also print a hash of every tick's command (bit-exact run comparison)\n"
                "  --trace: every walking tick against the gait sample the controller played (CSV)");
      return 0;
    }
    else {
      std::fprintf(stderr, "rtc_sim_loop: bad argument '%s'\n", argv[i]);
      return 2;
    }
  }
  const double subs = timestep > 0 ? p.dt / timestep : 1;
  if (solref_tc < 0 || timestep < 0 || std::fabs(subs - std::round(subs)) > 1e-9) {
    std::fprintf(stderr, "rtc_sim_loop: --solref and --timestep must be positive, the step a "
                         "divisor of the %g s tick\n", p.dt);
    return 2;
  }
  rtc_test::Harness h;
  std::string e = h.init(COSMOS_MODEL_DIR "/cosmos.xml", p);
  if (!e.empty()) {
    std::fprintf(stderr, "rtc_sim_loop: %s\n", e.c_str());
    return 1;
  }
  for (int b = 0; b < h.model()->nbody; ++b) {
    h.model()->body_mass[b] *= mass_scale;
    for (int k = 0; k < 3; ++k) h.model()->body_inertia[3 * b + k] *= mass_scale;
  }
  if (solref_tc > 0)
    for (int g = 0; g < h.model()->ngeom; ++g) {
      h.model()->geom_solref[2 * g] = solref_tc;
      h.model()->geom_solref[2 * g + 1] = 1;
    }
  if (timestep > 0) h.model()->opt.timestep = timestep;
  if (slope_deg != 0 && !rtc_test::tilt_floor(h.model(), h.data(), slope_deg * M_PI / 180)) {
    std::fprintf(stderr, "rtc_sim_loop: cannot tilt the floor\n");
    return 1;
  }
  h.use_estimator = use_est;
  h.shadow_estimator = shadow;
  h.verbose = true;
  std::vector<rtc_test::Phase> ph = {{RTC_MODE_STAND, stand, 0}, {RTC_MODE_WALK, step, 0}};
  for (int i = 0; i < 3; ++i) ph[1].push[i] = push[i];
  ph[1].push_at = push_at < 0 ? 5.0 : push_at;
  ph[1].push_for = 0.1;
  if (walk > 0) ph.push_back({RTC_MODE_WALK, walk, v});
  if (case1) {  // scenarios/level_walk.json: stand 1 s, then its profile for 19 s
    ph = {{RTC_MODE_STAND, 1.0, 0}, {RTC_MODE_WALK, 19.0, 0}};
    ph[1].profile = {{0, 0}, {2, 0}, {7, 1}, {11, 1}, {16, 0}, {19, 0}};
  }
  if (walk05) {  // scenarios/variants/walk05_base.json; --push-x/-y at scenario time 10 s
    ph = {{RTC_MODE_STAND, 1.0, 0}, {RTC_MODE_WALK, 14.0, 0}};
    ph[1].profile = {{0, 0}, {2, 0}, {4, 0.5}, {14, 0.5}};
    for (int i = 0; i < 3; ++i) ph[1].push[i] = push[i];
    ph[1].push_at = (push_at < 0 ? 10.0 : push_at) - ph[0].duration;  // into the walk
    ph[1].push_for = 0.1;
  }
  std::vector<rtc_test::TickRecord> rec;
  if (case1) rtc_test::record_ticks(&h, &rec);
  FILE* tf = nullptr;
  if (!trace.empty()) {
    tf = std::fopen(trace.c_str(), "w");
    if (!tf) {
      std::fprintf(stderr, "rtc_sim_loop: cannot write '%s'\n", trace.c_str());
      return 1;
    }
    rtc_test::trace_ticks(&h, tf);
  }
  std::vector<rtc_test::Stats> st;
  h.run(ph, &st, csv);
  if (tf) std::fclose(tf);
  const char* names[] = {"stand", case1 ? "case1" : "step", "walk"};
  for (size_t i = 0; i < st.size(); ++i) print(names[i], st[i]);
  if (case1) {  // the 1 m/s plateau: 7..11 s into walking, after the 1 s stand
    const rtc_test::GaitCompare g =
        rtc_test::compare_to_gait(h.controller()->lib, rec, 8.0, 12.0, 1.0);
    std::printf("plateau vs gait (%s, %d steps): rms sim-gait CoG vx %.4f m/s, CoG z %.4f m "
                "(mean %+.4f), knee qd %.3f rad/s, knee tau %.2f N m; torso height - body_z rms "
                "%.4f m; step time gait %.4f, left %.4f right %.4f s, max dev %.4f s; window",
                g.ok ? "ok" : "no window", g.steps, g.rms_cog_vx, g.rms_cog_z, g.mean_cog_z_err,
                g.rms_knee_qd, g.rms_knee_tau, g.rms_height, g.gait_step_time, g.step_time_left,
                g.step_time_right, g.step_time_dev_max);
    for (double x : g.window_step_times) std::printf(" %.4f", x);
    std::printf("; plateau vx mean %.4f m/s; targets clamped %lld ticks\n", g.vx_mean,
                (long long)h.controller()->targets_clamped);
  }
  if (use_est || shadow)
    std::printf("velocity from the InEKF: horizontal error vs ground truth rms %.3f max %.3f m/s\n",
                std::sqrt(h.v_err_sum2 / std::max(1L, h.v_err_n)), h.v_err_max);
  if (digest) std::printf("command digest %016llx\n", (unsigned long long)h.digest);
  return 0;
}
