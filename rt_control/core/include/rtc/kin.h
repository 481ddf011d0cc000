/* Kinematics and gravity of the exported kinematic tree (rtc_robot_params), and the
 * analytic sagittal leg IK. Pure functions on caller-owned memory. */
#ifndef RTC_KIN_H
#define RTC_KIN_H
#include "rtc_gaitlib_types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* World (or any reference) pose of every body for given base pose and joints. */
typedef struct {
  double R[RTC_NBODY][9];    /* body orientation, row-major 3x3 */
  double p[RTC_NBODY][3];    /* body frame origin, m */
  double com[RTC_NBODY][3];  /* body centre of mass, m */
  double axis[RTC_NBODY][3]; /* hinge axis in the reference frame (0 for the torso) */
  double anchor[RTC_NBODY][3]; /* hinge anchor, m */
} rtc_tree_state;

/* Forward kinematics. base_quat is w x y z; q is RTC_NJ joint angles, rad. */
void rtc_tree_fk(const rtc_robot_params *rp, const double base_pos[3], const double base_quat[4],
                 const double q[RTC_NJ], rtc_tree_state *ts);
/* Position of a site, m. */
void rtc_tree_site_pos(const rtc_tree_state *ts, const rtc_site_params *s, double pos[3]);
/* Whole-body centre of mass, m. */
void rtc_tree_com(const rtc_robot_params *rp, const rtc_tree_state *ts, double com[3]);
/* Joint gravity torques of the floating tree at zero velocity, N m (= MuJoCo's qfrc_bias
 * joint rows at qvel = 0): the torque that holds every link up against gravity. */
void rtc_tree_gravity(const rtc_robot_params *rp, const rtc_tree_state *ts, double tau[RTC_NJ]);
/* Adds J^T f to tau: joint torques produced by the force f (N) applied at point (m) of
 * body `body`. Only joints on the body's chain to the torso get a contribution. */
void rtc_tree_add_point_force(const rtc_robot_params *rp, const rtc_tree_state *ts, int body,
                              const double point[3], const double f[3], double tau[RTC_NJ]);

/* Planar (sagittal) leg: hip pitch -> knee -> ankle. Positions in the leg's hip-pitch
 * frame, relative to the hip pitch axis: x forward, z up, m. */
typedef struct {
  double l_thigh;    /* hip pitch axis -> knee axis, m */
  double l_shank;    /* knee axis -> ankle axis, m */
  double sole[2];    /* sole site in the foot frame (x, z), m */
  double hip_y[2];   /* lateral hip offset of [left, right] in the torso frame, m */
} rtc_leg_geom;

void rtc_leg_geom_from_robot(const rtc_robot_params *rp, rtc_leg_geom *g);
/* q = hip pitch, knee, ankle (rad). ankle = ankle axis position; foot_pitch = q0+q1+q2. */
void rtc_leg_fk(const rtc_leg_geom *g, const double q[3], double ankle[2], double *foot_pitch);
/* Analytic IK for ankle position and foot pitch (rad). Returns 0, or 1 if the target was
 * out of reach and was pulled in to the reachable shell (q still finite). */
int rtc_leg_ik(const rtc_leg_geom *g, const double ankle[2], double foot_pitch, double q[3]);
/* Joint rates for ankle velocity (m/s) and foot pitch rate (rad/s) at configuration q.
 * Returns 1 near the straight-knee singularity (rates then zero), else 0. */
int rtc_leg_ik_vel(const rtc_leg_geom *g, const double q[3], const double ankle_vel[2],
                   double foot_pitch_rate, double qd[3]);

/* Small 3-vector / rotation helpers shared by the blocks. */
void rtc_quat_to_mat(const double q[4], double R[9]);
void rtc_mat_vec(const double R[9], const double v[3], double out[3]);
void rtc_mat_tvec(const double R[9], const double v[3], double out[3]); /* R^T v */
/* ZYX Euler angles (roll about x, pitch about y, yaw about z) of a rotation. */
void rtc_mat_to_rpy(const double R[9], double rpy[3]);

#ifdef __cplusplus
}
#endif
#endif
