/* Velocity input for the controller from the contact-aided invariant EKF
 * (rt_control/estimator, rtc_inekf_*): feet from the exported kinematic tree, contacts from
 * the ankle F/T normal load. No allocation; caller owns the struct. */
#ifndef RTCD_VELEST_H
#define RTCD_VELEST_H
#include "rtc/rtc.h"
#include "rtc_inekf.h"
#include "rtc_inekf_contact.h"

typedef struct {
  rtc_inekf f;
  rtc_tree_state tree;   /* scratch */
  int started;
  int64_t last_us;
  rtc_inekf_contact det; /* contact from the ankle normal load, with hysteresis */
  double fk_var;         /* m^2, foot position variance from the leg kinematics */
  uint32_t faults;       /* latched rtc_inekf faults */
} rtcd_velest;

/* Returns 0, or -1 if the filter rejects its default parameters. */
int rtcd_velest_init(rtcd_velest *e);
/* One tick with the sensor packet taken at s->t_us. Writes the velocity of the torso's
 * centre of mass in the world frame (m/s) to v_world. Returns 0, or -1 if the packet is non-finite (v_world
 * then set to NaN so the controller faults safely). */
int rtcd_velest_step(rtcd_velest *e, const rtc_sensors *s, double v_world[3]);
#endif
