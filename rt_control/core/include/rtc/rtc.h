/* Cosmos feedback controller (Xie et al. 2023, Sec. 4, Fig. 2) as a fixed-rate,
 * allocation-free C11 library. The caller owns every struct; rtc_step() does no I/O,
 * never blocks and calls no allocator. One tick = one control period (1 ms). */
#ifndef RTC_RTC_H
#define RTC_RTC_H
#include <stdint.h>

#include "rtc/faults.h"
#include "rtc/kin.h"
#include "rtc/slope.h"
#include "rtc_gaitlib_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Modes: the values of control_request_t.MODE_*. RESET is a request only (it clears the
 * latched faults, then idles); the controller runs one of the other four. */
typedef enum { RTC_MODE_IDLE = 0, RTC_MODE_STAND = 1, RTC_MODE_WALK = 2, RTC_MODE_ESTOP = 3,
               RTC_MODE_RESET = 4 } rtc_mode;

/* Tasks input (Fig. 2 "Tasks"). */
typedef struct {
  int mode;        /* requested rtc_mode; an int, as it comes off the wire: a value outside
                    * the enum is a bad request (latched fault), not undefined behaviour */
  double v_target; /* forward speed target, m/s */
  double y_target; /* lateral target position, m (relative to where walking started) */
} rtc_request;

/* One sensor packet (robot_state_t) plus the velocity input. */
typedef struct {
  int64_t t_us;                 /* when the sample was taken (or arrived), on the clock of
                                 * rtc_step's now_us, us: the staleness reference */
  double q[RTC_NJ];             /* rad */
  double qd[RTC_NJ];            /* rad/s */
  double tau[RTC_NJ];           /* measured actuator torque, N m */
  double imu_quat[4];           /* world from IMU, w x y z */
  double imu_gyro[3];           /* IMU frame, rad/s */
  double imu_accel[3];          /* IMU frame, m/s^2 */
  double ankle_force[2][3];     /* [left, right] site frame, N */
  double ankle_torque[2][3];    /* N m */
  double v_world[3];            /* torso linear velocity, world, m/s (estimator input) */
} rtc_sensors;

/* Joint command, MIT style: tau = tau_ff + kp (q_des - q) + kd (qd_des - qd). tau_ff is
 * the motor command's feed-forward term (cosmos_joint_cmd_t.tau_ff), not the gait's torque
 * (rtc_gait_sample.tau): while controlling, kp = kd = 0 and tau_ff is the whole clamped
 * torque (joint PD, posture, gravity and the gait's share); in damping, tau_ff = 0 and kd
 * is the damping gain, so the drive damps even if the controller stops. */
typedef struct {
  double tau_ff[RTC_NJ];  /* total torque sent to the motor, N m */
  double q_des[RTC_NJ], qd_des[RTC_NJ], kp[RTC_NJ], kd[RTC_NJ];
  rtc_mode mode;   /* actually running */
  uint32_t faults; /* latched RTC_FAULT_* bits */
  rtc_side stance; /* the stance foot */
  double phase;    /* 0..1 in the current step */
  double step_time;/* s */
  int contact[2];  /* touchdown detector [left, right] */
} rtc_output;

/* Gains and thresholds. rtc_params_default() gives the tuned values (README). */
typedef struct {
  double dt;                    /* control period, s */
  int64_t stale_us;             /* sensor age that switches to damping, us */
  double kd_damp;               /* damping gain, N m s / rad */
  double kp[5], kd[5];          /* eq. (28), per leg joint (roll, yaw, pitch, knee, ankle) */
  double kp_swing_scale;        /* swing leg gains = scale * kp, kd */
  double kp_att[3], kd_att[3];  /* eq. (29) roll, pitch, yaw: N m / rad, N m s / rad */
  double k_sole_level;          /* walking stance sole pitch set in the world (1) or against
                                 * the torso (0) */
  double k_lat_gait;            /* swing sole y: the gait's foothold with LIP feedback on the
                                 * CoM's lateral state against the gait's (1, scaled by
                                 * gait_trust), or the LIP step-width rule alone (0) */
  double k_swing_ground;        /* swing sole height above the measured ground (1) or below
                                 * the torso's target height (0) */
  double stand_height;          /* torso origin above the soles when standing, m */
  double stand_com_x;           /* CoM ahead of the sole centre when standing, m */
  double walk_height_max;       /* torso height above the stance sole held far from the gait
                                 * (gait_trust 0), m: a bent knee keeps the reach to step */
  double trust_v0, trust_v1;    /* speed error |v - v_cmd| (m/s, sagittal; lateral: beyond
                                 * the gait's sway, see walk.c) where gait_trust starts to
                                 * fall and where it is 0 */
  double trust_drop_time;       /* s for gait_trust to fall from 1 to 0 */
  double trust_pose_drop_time;  /* s for gait_trust_pose to fall from 1 to 0 */
  double trust_recover_time;    /* s for gait_trust to come back from 0 to 1 */
  double fz_touchdown;          /* normal ankle force that means touchdown, N */
  double min_phase_touchdown;   /* phase before which touchdown is ignored */
  double step_width;            /* CoM inside the stance foot at the end of a step, m */
  double k_lat_v;               /* gain on the predicted end-of-step lateral speed (1 = LIP deadbeat) */
  double k_lat_y;               /* foot offset per metre of (y - y_target) */
  double lat_y_max;             /* that offset's bound, m (a push moves y by decimetres) */
  double k_fp_v;                /* sagittal foot placement gain on (v - v_cmd - v_int) / omega */
  double k_fp_v_off;            /* the same gain off the gait (gait_trust 0, after a push);
                                   it blends to k_fp_v as gait_trust comes back */
  double k_v_gait;              /* gait lookup: v_lookup = v_t + k gait_trust (v_t - v_meas) */
  double k_v_int;               /* integral speed correction, 1/s */
  double v_accel_max;           /* Tasks: speed command slew limit, m/s^2 */
  double v_filter_tc;           /* measured-velocity filter time constant, s */
  double shift_time;            /* weight shift before the first step, s */
  double shift_y;               /* torso shift toward the first stance foot, m */
  double support_blend_time;    /* weight transfer to the new stance leg, s */
  double blend_time;            /* phase fraction over which touchdown offsets fade */
  int use_gait_tau_ff;          /* walking: 1 the gait's joint torque as feed-forward, taking
                                 * over from tau_G with the stance foot's load share; 0 tau_G */
  double tilt_estop;            /* torso tilt that means e-stop, rad */
  double q_limit_margin;        /* beyond the joint range by this much is a fault, rad */
  double q_target_margin;       /* joint targets stay this far inside the range, rad */
  int torque_sat_ticks;         /* consecutive saturated ticks that latch a fault */
} rtc_params;

void rtc_params_default(rtc_params *p);

/* Which library gaits the lookup mixes, and how much of each. */
#define RTC_GAIT_PICK_MAX 4 /* two speed neighbours in each of two slope families */
/* Above the slope family's fastest gait its weight fades to 0 over this speed, m/s. */
#define RTC_GAIT_SLOPE_FADE_V 0.1
/* What the selection could use of the uphill family. */
typedef enum {
  RTC_GAIT_SLOPE_NONE = 0,     /* no uphill family in the library: level family only */
  RTC_GAIT_SLOPE_OK = 1,       /* uphill family usable */
  RTC_GAIT_SLOPE_REJECTED = -1 /* uphill family present but unusable: level only */
} rtc_gait_slope_status;
typedef struct {
  int n;                       /* gaits used, 1..RTC_GAIT_PICK_MAX */
  int idx[RTC_GAIT_PICK_MAX];  /* library indices */
  double w[RTC_GAIT_PICK_MAX]; /* weights, > 0, sum 1 */
  double slope_weight;         /* share of the uphill family, 0..1 */
  double slope_tan;            /* sum of w tan(gait slope) */
} rtc_gait_pick;

/* Gait Generation state. */
typedef struct {
  rtc_side stance;     /* the stance foot */
  double phase;        /* 0..1 */
  double step_time;    /* s, of the current step */
  double v_lookup;     /* speed the gait was looked up at, m/s */
  double slope;        /* ground slope the gait was looked up at, rad (+ = uphill) */
  rtc_gait_pick pick;  /* the gaits selected for (v_lookup, slope): one selection per tick */
  rtc_gait_slope_status pick_status; /* what pick could use of the uphill family */
  int steps;           /* steps taken since walking started */
  int just_switched;   /* 1 on the tick the stance leg changed */
} rtc_gait_generation;

/* Gait sample at one phase, LEFT-stance convention, relative to the stance sole. */
typedef struct {
  double body_x, body_z, body_pitch, swing_x, swing_z, swing_pitch, com_x, com_z;
  double swing_y, com_y; /* lateral, y left of the stance sole, m */
  double com_vy;         /* m/s */
  double body_vx, body_vz, swing_vx, swing_vz; /* m/s */
  double step_time;
  double tau[RTC_NJ]; /* the gait's joint torque (the optimiser's), LEFT stance, N m */
  double slope_tan; /* the ground the positions are on: z rises slope_tan per m of x (the
                       weighted tan(slope) of the gaits mixed); the shear adds the rest */
} rtc_gait_sample;


/* One tick's measurements: rtc_measure's output, which the blocks after it take as a
 * const argument in the same tick. Rewritten by every measured tick; the blocks never
 * write it. */
typedef struct {
  rtc_tree_state tree;    /* FK in the heading frame, measured attitude and joints */
  double rpy[3], rpy_rate[3]; /* torso roll, pitch, yaw (ZYX) and their rates */
  double tilt;            /* angle of the torso z axis from vertical, rad */
  double v_now[3];        /* measured velocity, heading frame, m/s */
  double v_filt[3];       /* v_now low-passed (v_filter_tc): the filter state c->v_filt
                             after this tick's update, m/s */
  double slope;           /* ground slope estimate, rad (+ = uphill ahead): c->slope.est
                             after this tick's update */
  double slope_tan;       /* tan(slope) */
  double fz[2];           /* ankle normal load [left, right], N */
  double foot[2][3];      /* sole positions relative to the torso origin, heading frame */
  double com[3];          /* CoM relative to the torso origin, heading frame */
  int contact[2];         /* touchdown detector [left, right] */
} rtc_measurement;

typedef struct {
  /* Model: set by rtc_init, constant afterwards. */
  const rtc_robot_params *robot; /* the robot (kinematic tree, limits, mass) */
  const rtc_gaitlib *lib;        /* the gaits the lookup mixes */
  rtc_params p;
  rtc_leg_geom leg;
  double com_stand_x;     /* CoM x relative to the torso at the upright stand pose, m */

  /* State carried from tick to tick. */
  rtc_gait_generation gg;
  rtc_mode mode;
  uint32_t faults;
  int64_t ticks;
  int torque_sat_count;
  double mode_time;       /* s in the current mode */
  double v_filt[3];       /* filtered measured velocity, m/s */
  double v_int;           /* integral speed correction, m/s */
  double v_cmd;           /* slew-limited speed command, m/s */
  double y_est;           /* lateral position integrated from v, m */
  double yaw_ref;         /* heading held while walking, rad */
  double start_off[2][3]; /* per leg: measured - nominal foot position at the start of the
                             current step (faded out over blend_time), m */
  int start_pending;      /* a step started (weight shift, stance switch) whose start_off
                             the walking targets have not taken yet */
  double shift_t;         /* s into the weight shift before walking */
  double since_switch;    /* s since the last stance switch */
  int stop_requested;     /* walking: stand at the next touchdown */
  rtc_slope slope;         /* measured ground slope (slope.c) */
  double gait_trust;       /* walking: 1 plays the gait's height, pitch, sole pitch and
                              torque; 0 holds the feedback's targets (after a push) */
  double gait_trust_pose;  /* the same for the torso height and pitch (falls slower) */
  int64_t targets_clamped;     /* walking ticks on which a joint target was clamped to the
                                  range (q_target_margin) */
  int64_t gait_slope_rejected; /* walking ticks uphill while the library's uphill gait
                                  family was unusable (level gaits sheared instead) */

  /* Per tick. */
  rtc_measurement meas;   /* this tick's rtc_measure output (the last measured tick's) */
} rtc_controller;

/* robot and lib are kept as pointers and must outlive c (rtc_robot() and
 * rtc_gaitlib_default() give the compiled-in ones). Returns 0, or -1 if an argument is
 * NULL, p is invalid or lib has no gait. */
int rtc_init(rtc_controller *c, const rtc_robot_params *robot, const rtc_gaitlib *lib,
             const rtc_params *p);
/* Back to idle; latched faults are kept (only a RESET request clears them). */
void rtc_reset(rtc_controller *c);
/* One control tick. now_us is the controller's clock for the staleness check. */
void rtc_step(rtc_controller *c, const rtc_request *req, const rtc_sensors *s, int64_t now_us,
              rtc_output *out);

/* --- Blocks, public for unit tests --- */
/* Gait selection from lib[0..n-1] for speed v (m/s) on ground slope `slope` (rad, + =
 * uphill): the level family (slope 0) and the uphill family (the smallest positive
 * slope s5 in lib), each linear between its two speed neighbours (clamped at its ends),
 * mixed with the uphill family's weight clamp(slope / s5, 0, 1), faded out above its
 * fastest speed. An uphill family with speeds out of order, a bad step time or a slope
 * beyond RTC_SLOPE_MAX is not used (RTC_GAIT_SLOPE_REJECTED). */
rtc_gait_slope_status rtc_gait_select(const rtc_gait *lib, int n, double v, double slope, rtc_gait_pick *pick);
/* The gaits of pick (indices into lib) at phase s (0..1), linear between phase samples,
 * mixed by pick's weights. */
void rtc_gait_sample_pick(const rtc_gaitlib *lib, const rtc_gait_pick *pick, double s,
                          rtc_gait_sample *out);
/* The swing sole's y at the end of the step (s = 1) of pick's mix, LEFT stance: what
 * rtc_gait_sample_pick(lib, pick, 1, out) gives as out->swing_y. */
double rtc_gait_landing_y(const rtc_gaitlib *lib, const rtc_gait_pick *pick);
/* Gait library lookup at speed v (m/s), ground slope (rad) and phase s (0..1): the
 * selection above, then rtc_gait_sample_pick. Returns rtc_gait_select's status. */
rtc_gait_slope_status rtc_gait_lookup(const rtc_gaitlib *lib, double v, double slope, double s,
                                      rtc_gait_sample *out);
void rtc_gait_generation_init(rtc_gait_generation *g, const rtc_gaitlib *lib);
/* Selects the gaits for (v_lookup, slope) into g->pick, advances the phase; switches
 * stance at touchdown of the swing foot (after min_phase) or when the phase reaches 1.
 * Returns 1 on a switch. */
int rtc_gait_generation_step(rtc_gait_generation *g, const rtc_gaitlib *lib, const rtc_params *p,
                             double v_lookup, double slope, int swing_contact);

/* Inverse Kinematics block: joint targets putting leg's sole at p (heading frame,
 * relative to the torso origin, m) with velocity v (m/s), the torso assumed upright and
 * the sole parallel to the measured ground against it, so that the leg's PD holds the
 * torso upright (standing); clamped q_target_margin inside the joint range. */
void rtc_leg_targets(const rtc_controller *c, const rtc_measurement *m, int leg,
                     const double p[3], const double v[3], double q[5], double qd[5]);

#ifdef __cplusplus
}
#endif
#endif
