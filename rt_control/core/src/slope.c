/* Walking on a slope: the ground pitch is measured from the loaded foot, whose sole lies
 * flat on the ground, and the level gait is sheared onto it with the soles parallel to
 * the ground and the torso upright (gravity stays vertical: the CoM is kept over the
 * support exactly as on level ground). */
#include <math.h>

#include "slope.h"

double rtc_sole_pitch(const rtc_controller *c, int leg) {
  const double *R = c->tree.R[rtc_robot()->sole[leg].body];
  /* The sole's x axis (first column) in the heading frame: its rise over its run. */
  return atan2(R[6], R[0]);
}

/* Centre of pressure ahead of the sole centre, m, from the ankle F/T (the wrench on the
 * foot from the shank, in the ankle site frame): a light foot in balance carries the
 * ground force at the CoP, so tau_y = h f_ground_x + dx f_ground_z about the ankle. */
static double cop_x(const rtc_sensors *s, int leg, double load) {
  const rtc_robot_params *rp = rtc_robot();
  const double h = rp->ankle_ft[leg].pos[2] - rp->sole[leg].pos[2];
  const double dx = (s->ankle_torque[leg][1] + h * s->ankle_force[leg][0]) / load;
  return dx - (rp->sole[leg].pos[0] - rp->ankle_ft[leg].pos[0]);
}

void rtc_slope_update(rtc_controller *c, const rtc_sensors *s) {
  const rtc_robot_params *rp = rtc_robot();
  const double min_load = RTC_SLOPE_MIN_LOAD * rp->total_mass * rp->gravity;
  double w_all = 0, s_all = 0, w_sum = 0, s_sum = 0;
  for (int l = 0; l < 2; ++l) {
    const double pitch = rtc_sole_pitch(c, l);
    w_all += 1;
    s_all += pitch;
    c->slope.cop_x[l] = 0;
    if (!(c->fz[l] > 0)) continue;
    c->slope.cop_x[l] = cop_x(s, l, c->fz[l]);
    if (c->fz[l] > min_load && fabs(c->slope.cop_x[l]) < RTC_SLOPE_COP_BAND) {
      w_sum += c->fz[l];
      s_sum += c->fz[l] * pitch;
    }
  }
  if (!c->slope.valid) { /* first tick: the robot starts with its soles on the ground */
    w_sum = w_all, s_sum = s_all;
  }
  if (!(w_sum > 0)) return; /* no foot is flat and loaded: keep the last estimate */
  double m = s_sum / w_sum;
  m = m > RTC_SLOPE_MAX ? RTC_SLOPE_MAX : (m < -RTC_SLOPE_MAX ? -RTC_SLOPE_MAX : m);
  if (!c->slope.valid) {
    c->slope.est = m;
    c->slope.valid = 1;
  } else {
    c->slope.est += c->p.dt / (RTC_SLOPE_TC + c->p.dt) * (m - c->slope.est);
  }
  c->slope.tan = tan(c->slope.est);
}

void rtc_slope_shear(const rtc_controller *c, double p[3]) { p[2] += p[0] * c->slope.tan; }

double rtc_slope_foot_pitch(const rtc_controller *c) { return -c->slope.est; }
