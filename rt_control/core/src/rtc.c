/* rtc_step: Tasks -> safety -> Gait Generation -> IK / Lateral Adjust -> Joint and
 * Posture Control + gravity compensation -> clamped torque (Fig. 2). */
#include "rtc/rtc.h"

#include <math.h>
#include <string.h>

#include "control.h"
#include "measure.h"
#include "internal.h"

/* The speed integral's bound, m/s (anti-windup): after a push or a stumble it stays
 * within what the foot placement can correct. */
#define RTC_V_INT_MAX 0.3

void rtc_params_default(rtc_params *p) {
  static const double kp[5] = {600, 150, 300, 300, 200}, kd[5] = {8, 4, 15, 15, 3};
  memset(p, 0, sizeof *p);
  p->dt = 0.001;
  p->stale_us = 5000;
  p->kd_damp = 3.0;
  for (int k = 0; k < 5; ++k) p->kp[k] = kp[k], p->kd[k] = kd[k];
  p->kp_swing_scale = 1.0;
  p->k_sole_level = 1.0;
  p->k_swing_ground = 1.0;
  p->k_lat_gait = 0.0;
  p->kp_att[0] = 150; p->kp_att[1] = 600; p->kp_att[2] = 50;
  p->kd_att[0] = 10; p->kd_att[1] = 20; p->kd_att[2] = 5;
  p->stand_height = 0.575; /* the gaits walk at 0.575-0.585 m */
  p->stand_com_x = 0.0; /* CoM over the sole centre */
  p->walk_height_max = 0.56;
  p->trust_v0 = 0.15;
  p->trust_v1 = 0.3;
  p->trust_drop_time = 0.1;
  p->trust_pose_drop_time = 0.1;
  p->trust_recover_time = 1.0;
  p->fz_touchdown = 40;
  p->min_phase_touchdown = 0.6;
  p->step_width = 0.07;
  p->k_lat_v = 1.1;
  p->k_lat_y = 0.2;
  p->lat_y_max = 0.03;
  p->k_fp_v = 1.5;
  p->k_fp_v_off = 0.7;
  p->k_v_gait = 1.0;
  p->k_v_int = 0.3;
  p->v_accel_max = 0.2;
  p->v_filter_tc = 0.05;
  p->shift_time = 1.0;
  p->shift_y = 0.06;
  p->support_blend_time = 0.05;
  p->blend_time = 0.4;
  p->use_gait_tau_ff = 1;
  p->tilt_estop = 0.6;
  p->q_limit_margin = 0.05;
  p->q_target_margin = 0.1;
  p->torque_sat_ticks = 200;
}

/* CoM x relative to the torso origin at the nominal upright stand pose. */
static double stand_com_offset(const rtc_robot_params *rp) {
  double q[RTC_NJ] = {0}, com[3];
  const double zero[3] = {0, 0, 0}, quat[4] = {1, 0, 0, 0};
  rtc_tree_state ts;
  for (int l = 0; l < 2; ++l)
    for (int k = 0; k < 3; ++k) q[5 * l + 2 + k] = rp->stand_sagittal[k];
  rtc_tree_fk(rp, zero, quat, q, &ts);
  rtc_tree_com(rp, &ts, com);
  return com[0];
}

int rtc_init(rtc_controller *c, const rtc_robot_params *robot, const rtc_gaitlib *lib,
             const rtc_params *p) {
  if (!c || !robot || !lib || !lib->gaits || lib->count < 1 || !p || !(p->dt > 0)) return -1;
  memset(c, 0, sizeof *c);
  c->robot = robot;
  c->lib = lib;
  c->p = *p;
  rtc_leg_geom_from_robot(robot, &c->leg);
  c->com_stand_x = stand_com_offset(robot);
  rtc_reset(c);
  return 0;
}

void rtc_reset(rtc_controller *c) {
  rtc_gait_generation_init(&c->gg, c->lib);
  c->mode = RTC_MODE_IDLE;
  c->mode_time = 0;
  c->v_int = 0;
  c->v_cmd = 0;
  c->y_est = 0;
  c->shift_t = 0;
  c->since_switch = 0;
  c->stop_requested = 0;
  c->torque_sat_count = 0;
  for (int i = 0; i < 3; ++i) c->v_filt[i] = 0;
}

static int finite_n(const double *v, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

/* Checks the inputs; returns the new fault bits (the input is unusable if any is set). */
static uint32_t input_faults(const rtc_controller *c, const rtc_request *r, const rtc_sensors *s,
                             int64_t now_us) {
  uint32_t f = 0;
  if (!finite_n(s->q, RTC_NJ) || !finite_n(s->qd, RTC_NJ) || !finite_n(s->tau, RTC_NJ) ||
      !finite_n(s->imu_quat, 4) || !finite_n(s->imu_gyro, 3) || !finite_n(s->imu_accel, 3) ||
      !finite_n(&s->ankle_force[0][0], 6) || !finite_n(&s->ankle_torque[0][0], 6) ||
      !finite_n(s->v_world, 3) || !isfinite(r->v_target) || !isfinite(r->y_target))
    f |= RTC_FAULT_NONFINITE;
  if (now_us - s->t_us > c->p.stale_us || s->t_us - now_us > c->p.stale_us)
    f |= RTC_FAULT_STALE_SENSOR;
  return f;
}

static uint32_t state_faults(const rtc_controller *c, const rtc_measurement *m,
                             const rtc_sensors *s) {
  const rtc_robot_params *rp = c->robot;
  uint32_t f = 0;
  for (int j = 0; j < RTC_NJ; ++j)
    if (s->q[j] < rp->q_min[j] - c->p.q_limit_margin || s->q[j] > rp->q_max[j] + c->p.q_limit_margin)
      f |= RTC_FAULT_JOINT_LIMIT;
  if (m->tilt > c->p.tilt_estop) f |= RTC_FAULT_TILT;
  return f;
}

static void set_mode(rtc_controller *c, rtc_mode m) {
  if (m == c->mode) return;
  c->mode = m;
  c->mode_time = 0;
}

/* Tasks input: requested mode, with e-stop and faults latched. */
static void update_mode(rtc_controller *c, const rtc_measurement *m, const rtc_request *r) {
  if (r->mode == RTC_MODE_RESET) {
    c->faults = 0;
    rtc_reset(c);
    return;
  }
  if (r->mode == RTC_MODE_ESTOP) c->faults |= RTC_FAULT_ESTOP;
  if (r->mode < RTC_MODE_IDLE || r->mode > RTC_MODE_RESET) c->faults |= RTC_FAULT_BAD_REQUEST;
  const uint32_t stop = RTC_FAULT_ESTOP | RTC_FAULT_TILT;
  const uint32_t damp = RTC_FAULT_STALE_SENSOR | RTC_FAULT_NONFINITE | RTC_FAULT_JOINT_LIMIT |
                        RTC_FAULT_TORQUE_LIMIT;
  if (c->faults & stop) { set_mode(c, RTC_MODE_ESTOP); return; }
  if (c->faults & damp) { set_mode(c, RTC_MODE_IDLE); return; }
  if (r->mode == RTC_MODE_IDLE) set_mode(c, RTC_MODE_IDLE);
  if (r->mode == RTC_MODE_STAND && c->mode != RTC_MODE_WALK) set_mode(c, RTC_MODE_STAND);
  if (r->mode == RTC_MODE_STAND && c->mode == RTC_MODE_WALK) c->stop_requested = 1;
  if (r->mode == RTC_MODE_WALK && c->mode != RTC_MODE_WALK) {
    set_mode(c, RTC_MODE_WALK);
    rtc_gait_generation_init(&c->gg, c->lib);
    c->shift_t = 0;
    c->stop_requested = 0;
    c->yaw_ref = m->rpy[2];
    c->gait_trust = c->gait_trust_pose = 1;
    c->y_est = 0;
  }
}

/* Safe output: no torque, drive-side damping (holds even if commands stop). */
static void damping(const rtc_controller *c, const rtc_sensors *s, rtc_output *o) {
  for (int j = 0; j < RTC_NJ; ++j) {
    o->tau_ff[j] = 0;
    o->q_des[j] = isfinite(s->q[j]) ? s->q[j] : 0;
    o->qd_des[j] = 0;
    o->kp[j] = 0;
    o->kd[j] = c->p.kd_damp;
  }
}

static void walk_tick(rtc_controller *c, const rtc_measurement *m, const rtc_request *r,
                      rtc_targets *t) {
  if (c->gg.steps == 0 && c->shift_t < c->p.shift_time) {
    /* Weight shift onto the first stance (left) foot before lifting the right one. */
    c->shift_t += c->p.dt;
    double x = c->shift_t / c->p.shift_time;
    rtc_stand_targets(c, m, c->p.shift_y * x * x * (3 - 2 * x), t);
    c->start_pending = 1; /* the first step starts after the shift */
    return;
  }
  /* Tasks: the speed command follows the target at a bounded acceleration. */
  const double dv = c->p.v_accel_max * c->p.dt;
  const double e = r->v_target - c->v_cmd;
  c->v_cmd += e > dv ? dv : (e < -dv ? -dv : e);
  c->v_int += c->p.k_v_int * (c->v_cmd - m->v_filt[0]) * c->p.dt;
  c->v_int = c->v_int > RTC_V_INT_MAX ? RTC_V_INT_MAX : (c->v_int < -RTC_V_INT_MAX ? -RTC_V_INT_MAX : c->v_int);
  /* A slower gait when faster than commanded removes the few per cent the simulated robot
   * walks faster than its gait, within a step. Scaled by gait_trust, so that after a push
   * (the speed far from the gait's) the lookup stays at the command: unscaled, k_v_gait 1
   * looked up a slow gait after a forward push, and the recovery steps were too short
   * (9.4 N s survived against 18.8). */
  const double v_lookup = c->v_cmd + c->gait_trust * c->p.k_v_gait * (c->v_cmd - m->v_filt[0]);
  const int swing = 1 - c->gg.stance;
  c->since_switch += c->p.dt;
  if (rtc_gait_generation_step(&c->gg, c->lib, &c->p, v_lookup, m->slope,
                               m->contact[swing])) {
    c->since_switch = 0;
    c->start_pending = 1;
    if (c->stop_requested) {
      set_mode(c, RTC_MODE_STAND);
      rtc_stand_targets(c, m, 0, t);
      return;
    }
  }
  rtc_walk_update(c, m, r, c->start_pending);
  c->start_pending = 0;
  rtc_walk_targets(c, m, r, t);
  if (t->clamped) c->targets_clamped++;
  if (t->slope_rejected) c->gait_slope_rejected++;
}

static void fill_status(const rtc_controller *c, const rtc_measurement *m, rtc_output *o) {
  o->mode = c->mode;
  o->faults = c->faults;
  o->stance = c->gg.stance;
  o->phase = c->gg.phase;
  o->step_time = c->gg.step_time;
  o->contact[0] = m->contact[0];
  o->contact[1] = m->contact[1];
}

void rtc_step(rtc_controller *c, const rtc_request *r, const rtc_sensors *s, int64_t now_us,
              rtc_output *o) {
  c->ticks++;
  c->mode_time += c->p.dt;
  c->faults |= input_faults(c, r, s, now_us);
  /* The measurement is kept in c: a tick whose sensors are unusable reports the last
   * measured contacts. */
  const rtc_measurement *m = &c->meas;
  if (!(c->faults & (RTC_FAULT_NONFINITE | RTC_FAULT_STALE_SENSOR)) || r->mode == RTC_MODE_RESET) {
    rtc_measure(c, s, &c->meas);
    c->y_est += m->v_filt[1] * c->p.dt;
    if (c->mode != RTC_MODE_IDLE || r->mode != RTC_MODE_IDLE) c->faults |= state_faults(c, m, s);
  }
  update_mode(c, m, r);
  fill_status(c, m, o);
  if (c->mode != RTC_MODE_STAND && c->mode != RTC_MODE_WALK) {
    damping(c, s, o);
    return;
  }
  rtc_targets t;
  if (c->mode == RTC_MODE_STAND) rtc_stand_targets(c, m, 0, &t);
  else walk_tick(c, m, r, &t);
  const int sat = rtc_torques(c, m, s, &t, o);
  c->torque_sat_count = sat ? c->torque_sat_count + 1 : 0;
  if (c->torque_sat_count >= c->p.torque_sat_ticks) c->faults |= RTC_FAULT_TORQUE_LIMIT;
  fill_status(c, m, o);
}
