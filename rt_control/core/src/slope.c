/* Walking on a slope: the ground pitch is measured from the loaded foot, whose sole lies
 * flat on the ground, and the level gait is sheared onto it with the soles parallel to
 * the ground and the torso upright (gravity stays vertical: the CoM is kept over the
 * support exactly as on level ground). */
#include <math.h>

#include "slope_internal.h"

double rtc_sole_pitch(const rtc_controller *c, const rtc_measurement *m, int leg) {
  const double *R = m->tree.R[c->robot->sole[leg].body];
  /* The sole's x axis (first column) in the heading frame: its rise over its run. */
  return atan2(R[6], R[0]);
}

/* Centre of pressure ahead of the sole centre, m, from the ankle F/T (the wrench on the
 * foot from the shank, in the ankle site frame): a light foot in balance carries the
 * ground force at the CoP, so tau_y = h f_ground_x + dx f_ground_z about the ankle. */
static double cop_x(const rtc_robot_params *rp, const rtc_sensors *s, int leg, double load) {
  const double h = rp->ankle_ft[leg].pos[2] - rp->sole[leg].pos[2];
  const double dx = (s->ankle_torque[leg][1] + h * s->ankle_force[leg][0]) / load;
  return dx - (rp->sole[leg].pos[0] - rp->ankle_ft[leg].pos[0]);
}

/* Sole pitch of the feet that are loaded and flat, weighted by load and by how near the
 * CoP is to the sole centre (the soft contact turns the sole by the torque about its
 * centre). Returns the weighted mean pitch, rad; *w is the weight, N (0: no such foot). */
static double flat_feet_pitch(rtc_controller *c, const rtc_measurement *m, const rtc_sensors *s,
                              double *w) {
  const rtc_robot_params *rp = c->robot;
  const double min_load = RTC_SLOPE_MIN_LOAD * rp->total_mass * rp->gravity;
  double w_sum = 0, s_sum = 0;
  for (int l = 0; l < 2; ++l) {
    c->slope.cop_x[l] = m->fz[l] > 0 ? cop_x(c->robot, s, l, m->fz[l]) : 0;
    const double off = fabs(c->slope.cop_x[l]) / RTC_SLOPE_COP_BAND;
    if (!(m->fz[l] > min_load && off < 1)) continue;
    /* Walking: the stance foot in mid stance only. A foot that has just landed (heel
     * first, at the gait's sole pitch) or is about to lift still rolls while its CoP
     * crosses the centre; those samples pulled the estimate 0.6 deg under a 5 deg slope
     * in 15 s, and it follows them, since the stance sole is set to the estimate. */
    if (c->mode == RTC_MODE_WALK && c->gg.steps > 0 &&
        ((rtc_side)l != c->gg.stance || c->gg.phase < RTC_SLOPE_PHASE_MIN ||
         c->gg.phase > RTC_SLOPE_PHASE_MAX))
      continue;
    const double wl = m->fz[l] * (1 - off) * (1 - off);
    w_sum += wl;
    s_sum += wl * rtc_sole_pitch(c, m, l);
  }
  *w = w_sum;
  return w_sum > 0 ? s_sum / w_sum : 0;
}

static double clamp_slope(double m) {
  return m > RTC_SLOPE_MAX ? RTC_SLOPE_MAX : (m < -RTC_SLOPE_MAX ? -RTC_SLOPE_MAX : m);
}

void rtc_slope_update(rtc_controller *c, const rtc_measurement *m, const rtc_sensors *s) {
  const rtc_robot_params *rp = c->robot;
  double w;
  const double pitch = flat_feet_pitch(c, m, s, &w);
  if (!c->slope.valid) { /* first tick: the robot starts with its soles on the ground */
    const double m0 = 0.5 * (rtc_sole_pitch(c, m, 0) + rtc_sole_pitch(c, m, 1));
    if (!isfinite(m0)) return;
    c->slope.est = clamp_slope(m0);
    c->slope.valid = 1;
  } else if (w > 0 && isfinite(pitch)) { /* else keep the last estimate (a RESET tick may
                                       carry bad sensors: the state stays finite) */
    /* Full weight (the robot's weight on flat feet with centred CoPs) gives the time
     * constant RTC_SLOPE_TC; less trusted samples move the estimate less. */
    double trust = w / (rp->total_mass * rp->gravity);
    trust = trust > 1 ? 1 : trust;
    c->slope.est += trust * c->p.dt / (RTC_SLOPE_TC + c->p.dt) * (clamp_slope(pitch) - c->slope.est);
  }
  c->slope.tan = tan(c->slope.est);
}

void rtc_slope_shear(const rtc_measurement *m, double p[3]) { rtc_slope_shear_rest(m, 0, p); }

void rtc_slope_shear_rest(const rtc_measurement *m, double gait_tan, double p[3]) {
  p[2] += p[0] * (m->slope_tan - gait_tan);
}

double rtc_slope_foot_pitch(const rtc_measurement *m) { return -m->slope; }
