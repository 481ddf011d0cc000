/* Contact-aided invariant EKF (Hartley, Ghaffari, Eustice, Grizzle, IJRR 2020).
 *
 * State X in SE_{2+K}(3): torso (IMU) orientation R (body->world), velocity v
 * and position p in the world frame, plus the world position d_i of each foot
 * in contact (K <= RTC_INEKF_MAX_FEET). Optional gyro/accel biases b_g, b_a
 * sit outside the group ("imperfect" IEKF). Right-invariant error:
 *   X_true = Exp(xi) X_est,  b_true = b_est + zeta.
 * Covariance order (3x3 blocks): R v p d_0 d_1 b_g b_a. A foot slot that is not
 * in contact, and the bias blocks when biases are off, are kept all zero.
 *
 * Frames: world z up, gravity params.gravity; body = IMU frame; the caller
 * gives foot positions in the body (IMU) frame, from its leg kinematics.
 * Units: SI (rad, m, s). Caller owns all memory; no allocation, no I/O.
 */
#ifndef RTC_INEKF_H
#define RTC_INEKF_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RTC_INEKF_MAX_FEET 2
/* 3x3 block indices in the covariance. */
enum {
  RTC_INEKF_BLK_R = 0,
  RTC_INEKF_BLK_V = 1,
  RTC_INEKF_BLK_P = 2,
  RTC_INEKF_BLK_D0 = 3, /* foot i is block RTC_INEKF_BLK_D0 + i */
  RTC_INEKF_BLK_BG = 3 + RTC_INEKF_MAX_FEET,
  RTC_INEKF_BLK_BA = 4 + RTC_INEKF_MAX_FEET,
  RTC_INEKF_NBLK = 5 + RTC_INEKF_MAX_FEET
};
#define RTC_INEKF_NMAX (3 * RTC_INEKF_NBLK) /* 21: covariance storage side */

/* Fault bits: latched in rtc_inekf.faults until rtc_inekf_reset/clear. */
enum {
  RTC_INEKF_FAULT_NONFINITE_IMU = 1u << 0, /* NaN/Inf gyro, accel or dt: tick held */
  RTC_INEKF_FAULT_NONFINITE_FK = 1u << 1,  /* NaN/Inf foot position/cov: foot skipped */
  RTC_INEKF_FAULT_DT_RANGE = 1u << 2,      /* dt outside [dt_min, dt_max]: clamped */
  RTC_INEKF_FAULT_IMU_SATURATED = 1u << 3, /* |gyro| or |accel| axis over max: clamped */
  RTC_INEKF_FAULT_BAD_FK_COV = 1u << 4,    /* negative variance: foot skipped */
  RTC_INEKF_FAULT_UPDATE_REJECTED = 1u << 5 /* innovation or result not SPD: update skipped */
};

/* IMU sample in the body (IMU) frame. */
typedef struct {
  double gyro[3];  /* angular rate, rad/s */
  double accel[3]; /* specific force (what an accelerometer reads), m/s^2 */
} rtc_inekf_imu;

/* Every tunable number of the filter. rtc_inekf_params_default() fills it. */
typedef struct {
  /* Continuous white-noise densities (std of the rate, isotropic). */
  double gyro_noise;       /* rad/s/sqrt(Hz)       default 0.005 */
  double accel_noise;      /* m/s^2/sqrt(Hz)       default 0.05  */
  double gyro_bias_noise;  /* rad/s^2/sqrt(Hz)     default 1e-5  (random walk) */
  double accel_bias_noise; /* m/s^3/sqrt(Hz)       default 1e-4  (random walk) */
  double contact_noise;    /* m/s/sqrt(Hz) foot slip in body axes, default 0.02 */
  double fk_cov_floor;     /* m^2 added to each FK covariance diagonal, default 1e-8 */
  /* Prior (initial / reset) standard deviations. */
  double prior_rot;        /* rad,   default 0.1 */
  double prior_vel;        /* m/s,   default 0.5 */
  double prior_pos;        /* m,     default 0.01 (world origin is arbitrary) */
  double prior_gyro_bias;  /* rad/s, default 0.01 */
  double prior_accel_bias; /* m/s^2, default 0.1 */
  double gravity[3];       /* world-frame gravity, m/s^2, default (0, 0, -9.81) */
  /* Input guards. */
  double dt_min, dt_max;   /* s, dt is clamped to this range, default 1e-5, 0.02 */
  double gyro_max;         /* rad/s per axis (sensor range), default 34.9 (2000 deg/s) */
  double accel_max;        /* m/s^2 per axis (sensor range), default 156.9 (16 g) */
  double saturation_std;   /* a clamped sample's std, as a fraction of the range, default 1 */
  int estimate_bias;       /* 1: estimate gyro/accel biases (21 states), 0: fixed at 0 */
} rtc_inekf_params;

typedef struct {
  uint32_t ticks;          /* accepted steps */
  uint32_t nonfinite;      /* ticks rejected for a non-finite IMU sample or dt */
  uint32_t bad_fk;         /* foot measurements skipped (non-finite or bad cov) */
  uint32_t dt_clamped;
  uint32_t saturated;
  uint32_t update_rejected;
  uint32_t touchdowns;     /* foot states added */
  uint32_t liftoffs;       /* foot states marginalised */
} rtc_inekf_counts;

typedef struct {
  rtc_inekf_params prm;
  /* Estimate. */
  double R[3][3];                    /* body -> world rotation */
  double v[3];                       /* world velocity of the IMU, m/s */
  double p[3];                       /* world position of the IMU, m */
  double d[RTC_INEKF_MAX_FEET][3];   /* world foot positions (valid if foot_active) */
  double bg[3], ba[3];               /* gyro (rad/s) and accel (m/s^2) bias */
  double P[RTC_INEKF_NMAX][RTC_INEKF_NMAX]; /* covariance, blocks as above */
  int foot_active[RTC_INEKF_MAX_FEET]; /* 1: foot i is part of the state */
  uint32_t faults;                   /* latched RTC_INEKF_FAULT_* bits */
  rtc_inekf_counts counts;
  /* Scratch (kept here so the step needs no large stack arrays). */
  double U[3 * RTC_INEKF_MAX_FEET][RTC_INEKF_NMAX];
} rtc_inekf;

/* Fill p with the documented defaults. */
void rtc_inekf_params_default(rtc_inekf_params *p);

/* Copy params, set R = I, v = p = 0, biases 0, no feet, prior covariance.
 * Returns 0, or -1 if a parameter is non-finite or out of range (f untouched). */
int rtc_inekf_init(rtc_inekf *f, const rtc_inekf_params *p);

/* Back to the initial state of rtc_inekf_init (keeps params); clears faults
 * and counters. */
void rtc_inekf_reset(rtc_inekf *f);

/* Overwrite the nominal pose/velocity (e.g. from a known start), keeping the
 * covariance. R must be a rotation (it is re-orthonormalised). Feet are dropped.
 * Returns 0, or -1 on non-finite input (f untouched). */
int rtc_inekf_set_state(rtc_inekf *f, const double R[3][3], const double v[3],
                        const double p[3]);

/* One control tick: propagate with the IMU over dt, then handle contacts:
 *   contact[i] != 0 and foot i not in the state -> add it (touchdown) at
 *     d_i = p + R fk_pos[i]; its first correction is on the next tick;
 *   contact[i] == 0 and foot i in the state -> marginalise it (lift-off);
 *   contact[i] != 0 and foot i in the state -> correct with fk_pos[i].
 * fk_pos[i]: foot position in the body (IMU) frame, m.
 * fk_cov[i]: its 3x3 covariance, m^2 (symmetrised, floored).
 * dt: s since the previous tick. Returns the fault bits raised this tick.
 * A non-finite IMU sample or dt is rejected whole: the estimate is held. */
uint32_t rtc_inekf_step(rtc_inekf *f, const rtc_inekf_imu *imu,
                        const int contact[RTC_INEKF_MAX_FEET],
                        const double fk_pos[RTC_INEKF_MAX_FEET][3],
                        const double fk_cov[RTC_INEKF_MAX_FEET][3][3], double dt);

/* The stages of rtc_inekf_step, for callers that run them separately.
 * Neither checks more than its own inputs. Return fault bits raised. */
uint32_t rtc_inekf_propagate(rtc_inekf *f, const rtc_inekf_imu *imu, double dt);
uint32_t rtc_inekf_contacts(rtc_inekf *f, const int contact[RTC_INEKF_MAX_FEET],
                            const double fk_pos[RTC_INEKF_MAX_FEET][3],
                            const double fk_cov[RTC_INEKF_MAX_FEET][3][3]);

/* Foot position covariance from joint encoder noise through the leg
 * Jacobian: cov = J diag(enc_var) J^T + floor I. J: 3 x n row-major (m/rad,
 * body frame, the leg's n joints), enc_var[n]: encoder variances (rad^2),
 * floor: m^2 (e.g. for link-length error). n <= 8; returns 0, or -1 (cov
 * untouched) if n is out of range or an input is non-finite. */
int rtc_inekf_fk_cov(const double *J, int n, const double *enc_var, double floor_var,
                     double cov[3][3]);

/* Number of active error-state dimensions: 9 + 3*(feet in state) (+6 biases). */
int rtc_inekf_dim(const rtc_inekf *f);
/* 1 if block b (RTC_INEKF_BLK_*) is part of the state. */
int rtc_inekf_block_active(const rtc_inekf *f, int b);
/* Body-frame velocity R^T v (m/s), what a velocity controller usually wants. */
void rtc_inekf_body_velocity(const rtc_inekf *f, double vb[3]);
/* Clear latched faults (counters are kept). */
void rtc_inekf_clear_faults(rtc_inekf *f);

#ifdef __cplusplus
}
#endif
#endif
