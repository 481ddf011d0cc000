/* Walking targets: Gait Generation output -> sagittal IK, Lateral Adjust (LIP step-width
 * rule), velocity feedback (foot placement). */
#include <math.h>

#include "control.h"
#include "slope_internal.h"

static double smooth01(double x) {
  x = x < 0 ? 0 : (x > 1 ? 1 : x);
  return x * x * (3 - 2 * x);
}

static double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

#define RTC_LATERAL_SWAY 0.3 /* m/s: the gaits' lateral speed swings within this */
/* The pendulum height's floor: a CoM measured near the sole (a fall) would make the LIP
 * rate sqrt(g / h) diverge. */
#define RTC_LIP_HEIGHT_MIN 0.2
/* The swing sole's width from the stance sole, m: at least this, so the soles do not
 * touch; at most this: with 0.40, after a 7.5-10 N s sideways push the steps alternated
 * between the two limits while the robot walked sideways faster and faster until it
 * fell. */
#define RTC_SWING_WIDTH_MIN 0.10
#define RTC_SWING_WIDTH_MAX 0.60
/* The heading correction one swing applies through its hip yaw, rad: a large heading
 * error is turned over several steps, inside the hip yaw range (+-0.6). */
#define RTC_SWING_YAW_MAX 0.3

/* Lateral Adjust: swing sole y (heading frame, relative to the torso origin). With the
 * hips 0.15 m apart and no ankle roll, lateral balance comes from where the swing foot
 * lands. LIP step-width rule: predict the CoM at the end of this step, then place the
 * foot so that the next step ends with the CoM step_width inside the new stance foot,
 * the symmetric orbit of stepping in place (deadbeat for the linear pendulum). */
static double swing_y(const rtc_controller *c, const rtc_measurement *m, const rtc_request *req,
                      const rtc_gait_sample *g, int st) {
  const double side = st == RTC_LEFT ? -1.0 : 1.0; /* the swing foot's side */
  const double h = m->com[2] - m->foot[st][2];
  const double w = sqrt(c->robot->gravity / (h > RTC_LIP_HEIGHT_MIN ? h : RTC_LIP_HEIGHT_MIN));
  const double T = c->gg.step_time, rem = (1 - c->gg.phase) * T;
  const double y = m->com[1] - m->foot[st][1], v = m->v_now[1];
  const double ch = cosh(w * rem), sh = sinh(w * rem);
  const double yT = y * ch + v / w * sh, vT = y * w * sh + v * ch;
  const double y0 = (-side * c->p.step_width - c->p.k_lat_v * vT / w * sinh(w * T)) / cosh(w * T);
  /* Feet a little toward the side we are on make the CoM fall toward the target. */
  /* Position feedback, bounded: after a push y is off by decimetres, and the full term
   * would widen or narrow the recovery steps toward their limits. */
  const double dy = clampd(c->p.k_lat_y * (c->y_est - req->y_target), -c->p.lat_y_max, c->p.lat_y_max);
  double p = m->foot[st][1] + yT - y0 + dy;
  /* The gait's own foothold (mirrored for right stance), moved by the same LIP law applied
   * to the CoM's lateral state minus the gait's at this phase: on the gait the foot lands
   * where the optimiser put it (CoM 0.072-0.074 m inside it, 0.147-0.149 m from the stance
   * sole, a 1 cm sway), off it the deadbeat correction is the rule's. */
  const double a = c->p.k_lat_gait * c->gait_trust;
  if (a > 0) {
    const double mir = st == RTC_LEFT ? 1.0 : -1.0;
    const double ey = y - mir * g->com_y, ev = v - mir * g->com_vy;
    const double eyT = ey * ch + ev / w * sh, evT = ey * w * sh + ev * ch;
    const double pg = m->foot[st][1] + mir * rtc_gait_landing_y(c->lib, &c->gg.pick) + eyT +
                      c->p.k_lat_v * evT / w * tanh(w * T) + dy;
    p = a * pg + (1 - a) * p;
  }
  const double d = side * (p - m->foot[st][1]); /* width from the stance foot */
  if (d < RTC_SWING_WIDTH_MIN) p = m->foot[st][1] + side * RTC_SWING_WIDTH_MIN;
  if (d > RTC_SWING_WIDTH_MAX) p = m->foot[st][1] + side * RTC_SWING_WIDTH_MAX;
  return p;
}

/* The torso height played: the gait's body_z, or far from the gait (gait_trust 0) at most
 * walk_height_max above the gait's own ground under the torso (a slope gait's torso is
 * body_x slope_tan higher over that ground than over the stance sole). The gaits walk on
 * a near-straight knee (0.575-0.585 m), which leaves no reach for the recovery steps
 * after a push. *vz: its rate. */
static double body_height(const rtc_controller *c, const rtc_gait_sample *g, double *vz) {
  const double rise = g->body_x * g->slope_tan;
  double z = g->body_z, v = g->body_vz;
  if (g->body_z - rise > c->p.walk_height_max) {
    z = c->p.walk_height_max + rise;
    v = g->body_vx * g->slope_tan;
  }
  const double a = c->gait_trust_pose;
  if (vz) *vz = a * g->body_vz + (1 - a) * v;
  return a * g->body_z + (1 - a) * z;
}

/* gait_trust: 1 near the gait, falling to 0 as the measured speed leaves it (a push), so
 * the gait's height, pitch, sole pitch and torque, which assume the gait's state, give
 * way to the feedback (upright torso, flat soles, tau_G, a bent knee); it falls over
 * trust_drop_time (a step in the pitch target is itself a push) and comes back over
 * trust_recover_time. Sagittal: |v - v_cmd|; lateral: the speed
 * beyond the gait's own sway (about +-0.3 m/s at 0.5 m/s). */
static void update_trust(rtc_controller *c, const rtc_measurement *m) {
  const double ex = fabs(m->v_filt[0] - c->v_cmd);
  const double ey = fabs(m->v_filt[1]) - RTC_LATERAL_SWAY;
  const double e = ex > ey ? ex : ey;
  const double band = c->p.trust_v1 - c->p.trust_v0;
  const double target = band > 0 ? 1 - smooth01((e - c->p.trust_v0) / band) : (e < c->p.trust_v0);
  const double up = c->p.trust_recover_time > 0 ? c->p.dt / c->p.trust_recover_time : 1;
  const double down = c->p.trust_drop_time > 0 ? c->p.dt / c->p.trust_drop_time : 1;
  c->gait_trust = clampd(target, c->gait_trust - down, c->gait_trust + up);
  const double pdown = c->p.trust_pose_drop_time > 0 ? c->p.dt / c->p.trust_pose_drop_time : 1;
  c->gait_trust_pose = clampd(target, c->gait_trust_pose - pdown, c->gait_trust_pose + up);
}

static void nominal(const rtc_controller *c, const rtc_measurement *m, const rtc_request *req,
                    const rtc_gait_sample *g, double pst[3], double psw[3]) {
  const int st = c->gg.stance;
  const double bz = body_height(c, g, 0);
  const double omega = sqrt(c->robot->gravity / g->body_z);
  /* Velocity feedback at joint level (Sec. 5.2.1): Raibert-style foot placement on the
   * speed error, with an integral term that removes the gait's steady speed error. Its
   * gain falls to k_fp_v_off off the gait: after a push at 0.5 m/s the full gain placed
   * the recovery steps too far (19.7 / 14.5 N s forward / sideways survived at 8 push
   * times, against 30 / 16.4 with 0.7), while on the gait it holds the 5 deg walk's speed
   * (0.7 there makes it swing 0.04-0.37 m/s; rt_control/README.md). */
  const double kfp = c->p.k_fp_v_off + c->gait_trust * (c->p.k_fp_v - c->p.k_fp_v_off);
  const double dx = kfp * (m->v_filt[0] - c->v_cmd - c->v_int) / omega;
  pst[0] = -g->body_x;
  pst[1] = m->foot[st][1];
  pst[2] = -bz;
  /* The gait's swing foot relative to its CoM, placed relative to the measured CoM, so a
   * torso pitch error does not bias the foothold. */
  psw[0] = m->com[0] + g->swing_x - g->com_x + dx;
  psw[1] = swing_y(c, m, req, g, st);
  psw[2] = g->swing_z - bz;
  rtc_slope_shear_rest(m, g->slope_tan, pst);
  rtc_slope_shear_rest(m, g->slope_tan, psw);
  /* The gait's swing-sole height is above its ground: k_swing_ground 1 sets it above the
   * ground the stance sole stands on (measured), where 0 sets it below the torso's target
   * height, so that the torso's height error carries into the sole; at 1 m/s the torso
   * rides 5-6 mm low, the heel met the ground at phase 0.93 and every step was ~20 ms
   * short of the gait's (README "The swing sole's height"). */
  const double *fst = m->foot[st];
  const double above = g->swing_z - g->swing_x * g->slope_tan;
  const double zg = fst[2] + (psw[0] - fst[0]) * m->slope_tan + above;
  psw[2] += c->p.k_swing_ground * c->gait_trust * (zg - psw[2]);
}

/* At the start of a step: how far each foot is from the gait's start (off, per leg), the
 * offset the targets fade out over the step so that they do not jump. */
static void start_offsets(const rtc_controller *c, const rtc_measurement *m,
                          const rtc_request *req, double off[2][3]) {
  rtc_gait_sample g0;
  double pst[3], psw[3];
  rtc_gait_sample_pick(c->lib, &c->gg.pick, 0, &g0); /* this tick's selection (rtc_gait_generation_step) */
  nominal(c, m, req, &g0, pst, psw);
  const int st = c->gg.stance, sw = 1 - st;
  for (int i = 0; i < 3; ++i) {
    off[st][i] = m->foot[st][i] - pst[i];
    off[sw][i] = m->foot[sw][i] - psw[i];
  }
}

/* The gait's torque as feed-forward, mirrored for right stance. Returns the share of the
 * measured normal load on the stance foot: the gait's stance torque carries the whole body
 * on that foot, so it takes over from tau_G as the load arrives there (at the start of a
 * step MuJoCo's soft contact still has the weight on the other foot). */
static double feed_forward(const rtc_controller *c, const rtc_measurement *m,
                           const rtc_gait_sample *g, rtc_targets *t) {
  const int st = c->gg.stance, sw = 1 - st;
  for (int k = 0; k < 5; ++k) {
    const double mir = (st == RTC_RIGHT && k < 2) ? -1.0 : 1.0; /* roll, yaw mirror */
    t->tau_gait[5 * st + k] = mir * g->tau[k];
    t->tau_gait[5 * sw + k] = mir * g->tau[5 + k];
  }
  /* Below the touchdown threshold a sole's reading is the swinging foot's own inertia
   * (+-30 N at 1 m/s), not support: counted as load, it fed the swing leg a share of the
   * body's weight through tau_G and the leg rang at ~70 Hz. */
  const double f0 = c->p.fz_touchdown;
  const double fst = m->fz[st] > f0 ? m->fz[st] - f0 : 0;
  const double fsw = m->fz[sw] > f0 ? m->fz[sw] - f0 : 0;
  const double share = fst + fsw > 1.0 ? fst / (fst + fsw) : 1.0;
  t->gait_w = c->p.use_gait_tau_ff ? share * c->gait_trust : 0;
  return share;
}

void rtc_walk_update(rtc_controller *c, const rtc_measurement *m, const rtc_request *req,
                     int step_start) {
  if (step_start) start_offsets(c, m, req, c->start_off);
  update_trust(c, m);
}

void rtc_walk_targets(const rtc_controller *c, const rtc_measurement *m, const rtc_request *req,
                      rtc_targets *t) {
  const int st = c->gg.stance, sw = 1 - st;
  rtc_gait_sample g;
  rtc_gait_sample_pick(c->lib, &c->gg.pick, c->gg.phase, &g);
  /* walking uphill on the level family and the shear */
  t->slope_rejected = c->gg.pick_status == RTC_GAIT_SLOPE_REJECTED && c->gg.slope > 0;
  double pst[3], psw[3];
  nominal(c, m, req, &g, pst, psw);
  const double fade = 1 - smooth01(c->gg.phase / c->p.blend_time);
  for (int i = 0; i < 3; ++i) {
    if (i != 1) pst[i] += fade * c->start_off[st][i];
    psw[i] += fade * c->start_off[sw][i];
  }
  double bvz;
  body_height(c, &g, &bvz);
  double vst[3] = {-g.body_vx, 0, -bvz};
  double vsw[3] = {g.swing_vx - g.body_vx, 0, g.swing_vz - bvz};
  const double pitch = c->gait_trust_pose * g.body_pitch, sole = c->gait_trust * g.swing_pitch;
  rtc_slope_shear_rest(m, g.slope_tan, vst); /* linear: the rates shear with the positions */
  rtc_slope_shear_rest(m, g.slope_tan, vsw);
  double q5[5], qd5[5], Rst[9], Rsw[9];
  const double fp0 = rtc_slope_foot_pitch(m);
  /* Stance: the torso assumed at the gait's pitch, so the stance leg's PD holds it there;
   * the sole pitch set in the world with the measured pitch (k_sole_level). */
  rtc_pitch_matrix(pitch, Rst);
  const double fst = fp0 - pitch - c->p.k_sole_level * (m->rpy[1] - pitch);
  rtc_leg_ik_at(c, st, Rst, pst, vst, fst, q5, qd5);
  int clamped = rtc_clamp_targets(c, st, q5, qd5);
  for (int k = 0; k < 5; ++k) t->q[5 * st + k] = q5[k], t->qd[5 * st + k] = qd5[k];
  /* Swing: placed in the heading frame with the measured attitude, the sole at the gait's
   * pitch in the world. */
  for (int i = 0; i < 9; ++i) Rsw[i] = m->tree.R[0][i];
  rtc_leg_ik_at(c, sw, Rsw, psw, vsw, fp0 + sole - m->rpy[1], q5, qd5);
  clamped += rtc_clamp_targets(c, sw, q5, qd5);
  t->clamped = clamped > 0;
  double yaw_err = atan2(sin(m->rpy[2] - c->yaw_ref), cos(m->rpy[2] - c->yaw_ref));
  q5[1] = clampd(-yaw_err, -RTC_SWING_YAW_MAX, RTC_SWING_YAW_MAX); /* toe along the heading */
  for (int k = 0; k < 5; ++k) t->q[5 * sw + k] = q5[k], t->qd[5 * sw + k] = qd5[k];
  /* The legs' share of the weight: the measured load while the gait's torque plays, else
   * a blend over support_blend_time after the switch. */
  const double share = feed_forward(c, m, &g, t);
  const double w = smooth01(c->since_switch / c->p.support_blend_time);
  t->support_w[st] = c->p.use_gait_tau_ff ? share : (c->gg.steps == 0 ? 1.0 : w);
  t->support_w[sw] = 1 - t->support_w[st];
  t->pitch_ref = pitch;
  t->gain_scale[st] = 1;
  t->gain_scale[sw] = c->p.kp_swing_scale;
  t->posture_w[st] = 1;
  t->posture_w[sw] = 0;
}
