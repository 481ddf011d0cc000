/* libFuzzer target: the reply parser, the error-frame decoder and the
 * driver's receive path. Input is cut into 16-byte struct can_frame records
 * (any can_id, any DLC) that a fake bus hands to the driver. Invariants that
 * abort (so the fuzzer reports them): parsed values finite and inside the
 * range table, wrong lengths rejected, counters consistent. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mitcan.h"
#include "rtc_can.h"

typedef struct {
  const uint8_t *data;
  size_t size, pos;
} feed;

static int f_open(void *c, const char *n, const struct can_filter *f, int nf,
                  can_err_mask_t m, const char **w) {
  (void)c; (void)n; (void)f; (void)nf; (void)m; (void)w;
  return 3;
}
static int f_send(void *c, int fd, const struct can_frame *f) {
  (void)c; (void)fd; (void)f;
  return 0;
}
static int f_recv(void *c, int fd, struct can_frame *f, uint32_t *drops) {
  feed *s = c;
  (void)fd;
  if (s->pos + sizeof *f > s->size) return 0;
  memcpy(f, s->data + s->pos, sizeof *f);
  s->pos += sizeof *f;
  *drops = f->data[7]; /* exercise the drop counter too */
  return 1;
}
static void f_close(void *c, int fd) { (void)c; (void)fd; }
static const rtc_can_ops k_ops = {f_open, f_send, f_recv, f_close, NULL, NULL};

static void check_parse(const uint8_t *d, size_t len) {
  for (int a = 0; a < MITCAN_NUM_ACTUATORS; ++a) {
    const mitcan_range *r = mitcan_range_get((mitcan_actuator)a);
    mitcan_reply o;
    int rc = mitcan_parse_reply(r, d, len, &o);
    if ((len < 6 || len > 8) != (rc == MITCAN_EBADLEN)) abort();
    if (rc != MITCAN_OK) continue;
    if (!(o.p >= r->p_min && o.p <= r->p_max && o.v >= r->v_min &&
          o.v <= r->v_max && o.t >= r->t_min && o.t <= r->t_max)) abort();
    mitcan_cmd c;
    if (len == 8 && mitcan_unpack_cmd(r, d, len, &c) == MITCAN_OK &&
        !(c.kp >= r->kp_min && c.kp <= r->kp_max)) abort();
  }
  (void)mitcan_special_kind(d, len);
}

static void run_driver(const uint8_t *data, size_t size) {
  static rtc_can d;
  rtc_can_cfg cfg;
  rtc_can_cfg_default(&cfg);
  cfg.n_buses = 1;
  strcpy(cfg.bus[0].ifname, "fuzz0");
  cfg.bus[0].bitrate = 1000000;
  cfg.n_motors = 3;
  for (int i = 0; i < 3; ++i) {
    cfg.motor[i].id = (uint16_t)(i + 1);
    cfg.motor[i].type = (mitcan_actuator)(i % MITCAN_NUM_ACTUATORS);
    cfg.motor[i].reply_len = 6;
  }
  feed s = {data, size, 0};
  if (rtc_can_init(&d, &cfg, &k_ops, &s, NULL, 0) != RTC_CAN_OK) abort();
  rtc_can_request_seq(&d, RTC_CAN_REQ_ENABLE);
  double tau[3] = {1, 2, 3};
  rtc_can_meas meas[3];
  while (s.pos + sizeof(struct can_frame) <= s.size) {
    rtc_can_tick(&d, tau, NULL, NULL, NULL, NULL, meas);
  }
  const rtc_can_bus_stats *st = &d.bus[0].st;
  if (st->rx_reply + st->rx_badlen + st->rx_unknown + st->rx_malformed + st->err_frames != st->rx) abort();
  rtc_can_close(&d);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  for (size_t off = 0; off + sizeof(struct can_frame) <= size; off += sizeof(struct can_frame)) {
    struct can_frame f;
    memcpy(&f, data + off, sizeof f);
    rtc_can_bus_error e;
    (void)rtc_can_decode_error(&f, &e);
    check_parse(f.data, f.can_dlc); /* DLC > 8 must be rejected unread */
  }
  if (size >= 1) check_parse(data, size > 8 ? 8 : size);
  run_driver(data, size);
  return 0;
}
