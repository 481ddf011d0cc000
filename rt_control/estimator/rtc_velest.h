/* Velocity input for the controller from the contact-aided invariant EKF
 * (rt_control/estimator, rtc_inekf_*): feet from the exported kinematic tree, contacts from
 * the ankle F/T normal load. Beside it, for comparison only, the simple baseline the EKF
 * must beat (rtc_inekf_kinvel): stance-leg kinematic velocity -R (w x r_foot + J qd) with
 * R from the IMU's orientation output, low-pass filtered. No allocation; caller owns it. */
#ifndef RTC_VELEST_H
#define RTC_VELEST_H
#include "rtc/rtc.h"
#include "rtc_inekf.h"
#include "rtc_inekf_contact.h"
#include "rtc_inekf_kinvel.h"

typedef struct {
  const rtc_robot_params *robot; /* the robot's kinematic tree (rtc_velest_init) */
  rtc_inekf f;
  rtc_tree_state tree;   /* scratch */
  int started;
  int64_t last_us;
  rtc_inekf_contact det; /* contact from the ankle normal load, with hysteresis */
  double fk_var;         /* m^2, foot position variance from the leg kinematics */
  uint32_t faults;       /* latched rtc_inekf faults */
  rtc_inekf_kinvel base; /* baseline (comparison only; never fed to the controller) */
  double v_baseline[3];  /* baseline torso-CoM velocity, world, m/s (0 until a stance tick) */
  int contact[RTC_INEKF_MAX_FEET]; /* detector output of the last tick [left, right] */
} rtc_velest;

/* Every number of the velocity input: the library defaults, except the contact detector
 * (100 N on, 60 N off, 5-tick debounce) and the slip noise (0.01), plus the FK variance.
 * All listed in rt_control/estimator/README.md, "Noise and guard parameters". */
typedef struct {
  rtc_inekf_params ekf;
  rtc_inekf_contact_params contact;
  rtc_inekf_kinvel_params baseline;
  double fk_var; /* m^2, foot position variance per axis, default 3e-4 */
} rtc_velest_params;

void rtc_velest_params_default(rtc_velest_params *p);
/* Returns 0, or -1 if a block rejects its parameters (or fk_var is not > 0). */
/* robot (kept as a pointer, must outlive e; rtc_robot() is the compiled-in one) gives the
 * feet's kinematics. Returns 0, or -1 if robot is NULL or a block rejects its parameters
 * (or fk_var is not > 0). */
int rtc_velest_init_with(rtc_velest *e, const rtc_robot_params *robot, const rtc_velest_params *p);
/* rtc_velest_init_with the defaults: what the daemon runs. */
int rtc_velest_init(rtc_velest *e, const rtc_robot_params *robot);
/* One tick with the sensor packet s taken at t_us on the sensors' clock (the filter's dt
 * is the difference of successive t_us; s->t_us, the controller's staleness reference,
 * is not read). Writes the velocity of the torso's centre of mass in the world frame
 * (m/s) to v_world, and updates e->v_baseline. Returns 0, or -1 if the packet is
 * non-finite (v_world then set to NaN so the controller faults safely; the baseline
 * holds). */
int rtc_velest_step(rtc_velest *e, const rtc_sensors *s, int64_t t_us, double v_world[3]);
#endif
