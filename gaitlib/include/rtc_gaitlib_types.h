/* C types of the generated gait library (cosmos_gaitlib.h): the robot parameters the
 * controller needs, exported from models/cosmos.xml, and the gaits. Written by
 * gaitlib/writer (cosmos::write_gaitlib_header); never edit cosmos_gaitlib.h by hand.
 * Sizes are compile-time constants so the controller needs no allocation. */
#ifndef RTC_GAITLIB_TYPES_H
#define RTC_GAITLIB_TYPES_H

#define RTC_NJ 10          /* actuated joints, docs/CONVENTIONS.md order */
#define RTC_NBODY 11       /* torso + 5 links per leg; body 0 is the torso (root) */
#define RTC_GAIT_NPHASE 51 /* samples per gait, uniform in phase s = 0..1 */

/* A side: a leg, or which foot is the stance foot; also the index of the [left, right]
 * pairs. */
typedef enum { RTC_LEFT = 0, RTC_RIGHT = 1 } rtc_side;

/* One rigid body of the kinematic tree, all in MuJoCo's conventions. */
typedef struct {
  int parent;         /* parent body index, -1 for the torso */
  int joint;          /* actuated joint index 0..9 of this body's hinge, -1 for the torso */
  double pos[3];      /* body frame origin in the parent frame, m */
  double quat[4];     /* body frame orientation in the parent frame, w x y z */
  double jnt_axis[3]; /* hinge axis in the body frame (unit) */
  double jnt_pos[3];  /* hinge anchor in the body frame, m */
  double mass;        /* kg */
  double com[3];      /* centre of mass in the body frame, m */
  double iquat[4];    /* principal inertia frame in the body frame, w x y z */
  double inertia[3];  /* principal inertia, kg m^2 */
} rtc_body_params;

/* A site fixed in a body. */
typedef struct {
  int body;        /* body index 0..RTC_NBODY-1 */
  double pos[3];   /* in the body frame, m */
  double quat[4];  /* in the body frame, w x y z */
} rtc_site_params;

typedef struct {
  rtc_body_params body[RTC_NBODY];
  int joint_body[RTC_NJ];    /* body carrying joint i */
  double q_min[RTC_NJ];      /* joint range, rad */
  double q_max[RTC_NJ];
  double armature[RTC_NJ];   /* reflected rotor inertia, kg m^2 */
  double tau_max;            /* actuator torque limit, N m */
  double qd_max;             /* joint speed limit, rad/s */
  double total_mass;         /* kg */
  double stand_sagittal[3];  /* nominal hip pitch, knee, ankle when standing, rad */
  double gravity;            /* m/s^2, positive (gravity is -z) */
  rtc_site_params imu;
  rtc_site_params ankle_ft[2]; /* [left, right] */
  rtc_site_params sole[2];     /* [left, right] */
} rtc_robot_params;

/* One gait: ONE step with the LEFT leg in stance, sampled at s = k / (NPHASE-1).
 * Sagittal positions are relative to the stance sole site (x forward, z up). */
typedef struct {
  double target_speed;   /* m/s */
  double achieved_speed; /* m/s, mean CoG speed of the solution */
  double slope;          /* rad */
  double step_time;      /* s */
  double body_x[RTC_GAIT_NPHASE], body_z[RTC_GAIT_NPHASE], body_pitch[RTC_GAIT_NPHASE];
  double swing_x[RTC_GAIT_NPHASE], swing_z[RTC_GAIT_NPHASE], swing_pitch[RTC_GAIT_NPHASE];
  double com_x[RTC_GAIT_NPHASE], com_z[RTC_GAIT_NPHASE];
  /* Lateral (y left), relative to the stance sole site: the swing sole site, the CoG. */
  double swing_y[RTC_GAIT_NPHASE], com_y[RTC_GAIT_NPHASE];
  double q[RTC_GAIT_NPHASE][RTC_NJ];   /* rad, index 0..4 = stance (left) leg */
  double qd[RTC_GAIT_NPHASE][RTC_NJ];  /* rad/s */
  double tau[RTC_GAIT_NPHASE][RTC_NJ]; /* N m, feed-forward */
} rtc_gait;

/* A gait library: `count` gaits, contiguous from `gaits`, sorted by slope, then speed.
 * The controller takes it as a const input (rtc_init), as MuJoCo takes its mjModel. */
typedef struct {
  const rtc_gait *gaits;
  int count;
} rtc_gaitlib;

/* Provenance of one gait, strings as written by the generator. */
typedef struct {
  const char *name;
  const char *status; /* Ipopt status, or "bootstrap_not_optimised" */
  int iterations;
  double max_constraint_violation;
  double energy_change_per_step_j[4];
  int n_energy;
} rtc_gait_provenance;

#endif
