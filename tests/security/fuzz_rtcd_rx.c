/* libFuzzer target: rt_control's receive validation (rtcd_check.h) behind the lcm-gen
 * decoders of every message it reads. FUZZ_MSG selects the message:
 *   1 STATE: the input is a stream of datagrams, each [u16 little-endian length][bytes],
 *     checked in order against the last accepted one (so seq, utime and attitude history
 *     are exercised, not just one decode);
 *   2 REQUEST and 3 GROUND_TRUTH: the same framing, with the last accepted utime / seq.
 * Asserted for every accepted message: the daemon's invariants (finite, within bounds,
 * seq moving forward; never a RESET accepted). A violation traps. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "rtcd_check.h"

#define CHECK(c) \
  do {           \
    if (!(c)) __builtin_trap(); \
  } while (0)

static void state_ok(const cosmos_robot_state_t *m, const rtcd_state_ref *prev) {
  for (int j = 0; j < 10; ++j) {
    CHECK(isfinite(m->q[j]) && fabs(m->q[j]) <= RTCD_MAX_Q);
    CHECK(isfinite(m->qd[j]) && fabs(m->qd[j]) <= RTCD_MAX_QD);
  }
  for (int k = 0; k < 3; ++k) CHECK(fabs(m->imu_gyro[k]) <= RTCD_MAX_GYRO);
  CHECK(m->seq >= 0 && m->utime >= 0);
  if (prev->have) CHECK(m->seq > prev->seq && m->utime > prev->utime);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  rtcd_state_ref ref;
  rtcd_state_ref_init(&ref, 1000);
  int64_t req_utime = INT64_MIN, gt_seq = -1;
  size_t off = 0;
  while (off + 2 <= size) {
    size_t n = (size_t)data[off] | (size_t)data[off + 1] << 8;
    off += 2;
    if (n > size - off) n = size - off;
    const uint8_t *p = data + off;
    off += n;
#if FUZZ_MSG == 1
    cosmos_robot_state_t m;
    const int v = rtcd_check_state(&ref, p, (int)n, &m);
    CHECK(v >= 0 && v < RTCD_RX_KINDS && v != RTCD_RX_RESET);
    if (v == RTCD_RX_OK) {
      state_ok(&m, &ref);
      rtcd_state_ref_accept(&ref, &m, p, (int)n);
    }
#elif FUZZ_MSG == 2
    cosmos_control_request_t m;
    const int v = rtcd_check_request(req_utime, p, (int)n, &m);
    CHECK(v >= 0 && v < RTCD_RX_KINDS);
    if (v == RTCD_RX_OK) {
      CHECK(m.mode >= 0 && m.mode <= 3);
      CHECK(isfinite(m.v_target) && fabs(m.v_target) <= RTCD_MAX_V_TARGET);
      CHECK(isfinite(m.y_target) && fabs(m.y_target) <= RTCD_MAX_Y_TARGET);
      if (m.mode != 3) CHECK(m.utime >= req_utime);
      if (m.utime > req_utime) req_utime = m.utime;
    }
#else
    cosmos_sim_ground_truth_t m;
    const int v = rtcd_check_gt(gt_seq, p, (int)n, &m);
    if (v == RTCD_RX_OK) {
      for (int k = 0; k < 3; ++k) CHECK(isfinite(m.base_linvel[k]));
      CHECK(m.seq >= gt_seq);
      gt_seq = m.seq;
    }
#endif
  }
  return 0;
}
