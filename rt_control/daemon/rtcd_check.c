/* Message validation: see rtcd_check.h. */
#include "rtcd_check.h"

#include <math.h>
#include <string.h>

const char *const rtcd_rx_names[RTCD_RX_KINDS] = {"ok", "decode", "nonfinite", "implausible",
                                                  "old", "jump", "repeat", "conflict", "reset"};

void rtcd_state_ref_init(rtcd_state_ref *r, int64_t period_us) {
  memset(r, 0, sizeof *r);
  r->period_us = period_us > 0 ? period_us : 1000;
  r->seq = -1;
}

static int finite_n(const double *v, int n) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

static int within(const double *v, int n, double lim) {
  for (int i = 0; i < n; ++i)
    if (!(fabs(v[i]) <= lim)) return 0;
  return 1;
}

static int state_size(void) {
  cosmos_robot_state_t z;
  memset(&z, 0, sizeof z);
  return cosmos_robot_state_t_encoded_size(&z);
}

int rtcd_check_state(const rtcd_state_ref *r, const void *data, int size, cosmos_robot_state_t *m) {
  if (!data || size != state_size() || cosmos_robot_state_t_decode(data, 0, size, m) != size)
    return RTCD_RX_DECODE;
  if (!isfinite(m->sim_time) || !finite_n(m->q, 10) || !finite_n(m->qd, 10) || !finite_n(m->tau, 10) ||
      !finite_n(m->imu_quat, 4) || !finite_n(m->imu_gyro, 3) || !finite_n(m->imu_accel, 3) ||
      !finite_n(&m->ankle_force[0][0], 6) || !finite_n(&m->ankle_torque[0][0], 6))
    return RTCD_RX_NONFINITE;
  const double qn = sqrt(m->imu_quat[0] * m->imu_quat[0] + m->imu_quat[1] * m->imu_quat[1] +
                         m->imu_quat[2] * m->imu_quat[2] + m->imu_quat[3] * m->imu_quat[3]);
  if (m->seq < 0 || m->utime < 0 || !within(m->q, 10, RTCD_MAX_Q) || !within(m->qd, 10, RTCD_MAX_QD) ||
      !within(m->tau, 10, RTCD_MAX_TAU) || !within(m->imu_gyro, 3, RTCD_MAX_GYRO) ||
      !within(m->imu_accel, 3, RTCD_MAX_ACCEL) || !within(&m->ankle_force[0][0], 6, RTCD_MAX_FORCE) ||
      !within(&m->ankle_torque[0][0], 6, RTCD_MAX_TORQUE) || !(fabs(qn - 1.0) <= RTCD_QUAT_NORM_TOL))
    return RTCD_RX_IMPLAUSIBLE;
  if (!r->have) return RTCD_RX_OK;
  if (m->seq == r->seq)
    return (size == r->raw_n && memcmp(data, r->raw, (size_t)size) == 0) ? RTCD_RX_REPEAT
                                                                          : RTCD_RX_CONFLICT;
  if (m->seq < r->seq || m->utime <= r->utime) return RTCD_RX_OLD;
  const int64_t dseq = m->seq - r->seq, dt_us = m->utime - r->utime;
  if (dseq > RTCD_MAX_SEQ_JUMP || dt_us > dseq * 4 * r->period_us + 20000) return RTCD_RX_JUMP;
  /* Attitude: the rotation from the last sample is bounded by the larger gyro rate. */
  double dot = 0, g0 = 0, g1 = 0;
  for (int k = 0; k < 4; ++k) dot += r->quat[k] * m->imu_quat[k];
  dot = fabs(dot) / qn;
  if (dot > 1) dot = 1;
  for (int k = 0; k < 3; ++k) {
    g0 += r->gyro[k] * r->gyro[k];
    g1 += m->imu_gyro[k] * m->imu_gyro[k];
  }
  const double rate = sqrt(g0 > g1 ? g0 : g1), angle = 2 * acos(dot);
  if (angle > 1.5 * rate * 1e-6 * (double)dt_us + RTCD_ATT_MARGIN) return RTCD_RX_IMPLAUSIBLE;
  return RTCD_RX_OK;
}

void rtcd_state_ref_accept(rtcd_state_ref *r, const cosmos_robot_state_t *m, const void *data, int size) {
  r->have = 1;
  r->seq = m->seq;
  r->utime = m->utime;
  memcpy(r->quat, m->imu_quat, sizeof r->quat);
  memcpy(r->gyro, m->imu_gyro, sizeof r->gyro);
  r->raw_n = size <= RTCD_STATE_RAW_MAX ? size : 0;
  if (r->raw_n) memcpy(r->raw, data, (size_t)size);
}

int rtcd_check_request(int64_t last_utime, const void *data, int size, cosmos_control_request_t *m) {
  cosmos_control_request_t z;
  memset(&z, 0, sizeof z);
  if (!data || size != cosmos_control_request_t_encoded_size(&z) ||
      cosmos_control_request_t_decode(data, 0, size, m) != size)
    return RTCD_RX_DECODE;
  if (m->mode == COSMOS_CONTROL_REQUEST_T_MODE_ESTOP) { /* always honoured */
    m->v_target = m->y_target = 0;
    return RTCD_RX_OK;
  }
  if (m->mode == COSMOS_CONTROL_REQUEST_T_MODE_RESET) return RTCD_RX_RESET;
  if (!isfinite(m->v_target) || !isfinite(m->y_target)) return RTCD_RX_NONFINITE;
  if (m->mode < COSMOS_CONTROL_REQUEST_T_MODE_IDLE || m->mode > COSMOS_CONTROL_REQUEST_T_MODE_WALK ||
      !(fabs(m->v_target) <= RTCD_MAX_V_TARGET) || !(fabs(m->y_target) <= RTCD_MAX_Y_TARGET))
    return RTCD_RX_IMPLAUSIBLE;
  if (m->utime < last_utime) return RTCD_RX_OLD;
  return RTCD_RX_OK;
}

int rtcd_check_gt(int64_t last_seq, const void *data, int size, cosmos_sim_ground_truth_t *m) {
  cosmos_sim_ground_truth_t z;
  memset(&z, 0, sizeof z);
  if (!data || size != cosmos_sim_ground_truth_t_encoded_size(&z) ||
      cosmos_sim_ground_truth_t_decode(data, 0, size, m) != size)
    return RTCD_RX_DECODE;
  if (!finite_n(m->base_linvel, 3)) return RTCD_RX_NONFINITE;
  if (m->seq < last_seq) return RTCD_RX_OLD;
  return RTCD_RX_OK;
}
