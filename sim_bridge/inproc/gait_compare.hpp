// Simulation against the gait the controller looks up (paper Sec. 5.3, Fig. 13-14), in
// process: the same measure as tools/scenario/opt_vs_sim.py's rms_sim_minus_controller_gait
// (4 complete steps from the first left-stance step starting >= 1 s into the plateau, each
// resampled on 51 phase points, against the level gait at the plateau speed mirrored for
// right stance), plus the step times and the torso height against the gait's body_z.
#pragma once
#include <cstdio>
#include <vector>

#include "mj_harness.hpp"

namespace rtc_test {

struct TickRecord {
  double t;           // sim time after the tick, s
  int mode, stance;
  double com_z, com_vx;         // CoG (ground truth), m, m/s
  double knee_qd, knee_tau;     // left knee, measured, rad/s, N m
  double height, gait_body_z;   // torso origin above the stance sole (controller FK), gait's, m
};

struct GaitCompare {
  bool ok = false;
  int steps = 0;                 // complete plateau steps after the settle time
  double rms_cog_vx = 0, rms_cog_z = 0, rms_knee_qd = 0, rms_knee_tau = 0;
  double mean_cog_z_err = 0;     // mean sim - gait CoG z, m
  double vx_mean = 0;            // mean CoG vx over the plateau steps, m/s
  double rms_height = 0;         // torso height - gait body_z over the plateau steps, m
  double gait_step_time = 0;     // s
  double step_time_left = 0, step_time_right = 0;  // mean over the plateau steps, s
  double step_time_dev_max = 0;  // max |step time - gait step time| over the plateau, s
  std::vector<double> window_step_times;
};

// Records every tick into *rec (attach before Harness::run).
void record_ticks(Harness* h, std::vector<TickRecord>* rec);
// Writes every walking tick to f as CSV: the gait sample the controller played (relative to
// the stance sole), the measured torso height and swing sole relative to the stance sole,
// and per leg (stance, swing) q, q_des, qd, qd_des, the torque sent, the gait's torque and
// the gait's own joint angles (both mirrored for right stance, as the controller plays
// them). Chains any on_tick already attached.
void trace_ticks(Harness* h, FILE* f);
// The comparison over the plateau [t0, t1] (sim time, s) at speed v against lib's level
// gaits (the library the controller played: its rtc_controller.lib).
GaitCompare compare_to_gait(const rtc_gaitlib* lib, const std::vector<TickRecord>& rec, double t0,
                            double t1, double v);

}  // namespace rtc_test
