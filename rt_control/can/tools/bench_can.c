/* bench_can: per-tick cost of the CAN layer for 10 motors.
 *   codec: pack 10 MIT commands + parse 10 six-byte replies;
 *   driver: one rtc_can_tick (receive 10 replies, supervise, pack and send
 *           10 commands) against an in-memory bus, i.e. without syscalls.
 * Prints p50/p99/max in ns over many ticks. usage: bench_can [ticks] */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rtc_can.h"

#define NM 10

static double now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void report(const char *what, double *s, long n) {
  qsort(s, (size_t)n, sizeof *s, cmp);
  printf("%-44s p50 %7.0f ns  p99 %7.0f ns  max %8.0f ns  (%ld ticks)\n", what,
         s[n / 2], s[(long)(0.99 * (double)n)], s[n - 1], n);
}

static volatile double g_sink;

static void bench_codec(double *s, long n) {
  const mitcan_range *r = mitcan_range_get(MITCAN_COSMOS);
  uint8_t cmd[NM][8], rep[NM][8];
  for (int i = 0; i < NM; ++i) {
    mitcan_reply x = {.id = (uint8_t)(i + 1), .len = 6, .p = 0.1 * i, .v = 0.2, .t = 3.0};
    mitcan_pack_reply(r, &x, rep[i]);
  }
  for (long k = 0; k < n; ++k) {
    double t0 = now_ns(), acc = 0.0;
    for (int i = 0; i < NM; ++i) {
      mitcan_cmd c = {0.01 * (double)(k % 100), 0.5, 30.0, 1.0, 0.1 * i};
      mitcan_pack_cmd(r, &c, cmd[i]);
      mitcan_reply o;
      mitcan_parse_reply(r, rep[i], 6, &o);
      acc += o.p;
    }
    s[k] = now_ns() - t0;
    g_sink = acc + cmd[k % NM][0];
  }
}

/* In-memory bus: every command is answered at once. */
typedef struct { struct can_frame q[64]; int head, tail; } mem_bus;
static mem_bus g_bus[4];

static int m_open(void *c, const char *n, const struct can_filter *f, int nf,
                  can_err_mask_t m, const char **w) {
  (void)c; (void)f; (void)nf; (void)m; (void)w;
  return n[4] - '0';
}
static int m_send(void *c, int fd, const struct can_frame *f) {
  mem_bus *b = &g_bus[fd];
  mitcan_reply x = {.id = (uint8_t)f->can_id, .len = 6, .p = 0.3, .v = 0.1, .t = 2.0};
  struct can_frame *r = &b->q[b->tail++ & 63];
  memset(r, 0, sizeof *r);
  r->can_dlc = (uint8_t)mitcan_pack_reply((const mitcan_range *)c, &x, r->data);
  return 0;
}
static int m_recv(void *c, int fd, struct can_frame *f, uint32_t *drops) {
  (void)c; (void)drops;
  mem_bus *b = &g_bus[fd];
  if (b->head == b->tail) return 0;
  *f = b->q[b->head++ & 63];
  return 1;
}
static void m_close(void *c, int fd) { (void)c; (void)fd; }
static const rtc_can_ops k_mem = {m_open, m_send, m_recv, m_close, NULL, NULL};

static void bench_driver(double *s, long n) {
  static rtc_can d;
  rtc_can_cfg cfg;
  rtc_can_cfg_default(&cfg);
  cfg.n_buses = 4;
  const int bus_of[NM] = {0, 0, 0, 1, 1, 1, 2, 2, 3, 3};
  for (int b = 0; b < 4; ++b) {
    snprintf(cfg.bus[b].ifname, sizeof cfg.bus[b].ifname, "vcan%d", b);
    cfg.bus[b].bitrate = 1000000;
  }
  cfg.n_motors = NM;
  for (int i = 0; i < NM; ++i) {
    cfg.motor[i].bus = (uint8_t)bus_of[i];
    cfg.motor[i].id = (uint16_t)(i + 1);
    cfg.motor[i].type = MITCAN_COSMOS;
  }
  char msg[256];
  if (rtc_can_init(&d, &cfg, &k_mem, (void *)mitcan_range_get(MITCAN_COSMOS), msg, sizeof msg)) {
    fprintf(stderr, "bench_can: %s\n", msg);
    exit(1);
  }
  rtc_can_request_seq(&d, RTC_CAN_REQ_ENABLE);
  double tau[NM] = {0}, q[NM] = {0}, kp[NM], kd[NM];
  rtc_can_meas meas[NM];
  for (int i = 0; i < NM; ++i) { kp[i] = 30.0; kd[i] = 1.0; }
  rtc_can_tick(&d, tau, q, NULL, kp, kd, meas);
  for (long k = 0; k < n; ++k) {
    for (int i = 0; i < NM; ++i) tau[i] = 0.001 * (double)(k % 1000);
    double t0 = now_ns();
    uint32_t f = rtc_can_tick(&d, tau, q, NULL, kp, kd, meas);
    s[k] = now_ns() - t0;
    if (f) { fprintf(stderr, "bench_can: unexpected fault 0x%x\n", f); exit(1); }
  }
}

int main(int argc, char **argv) {
  if (argc > 1 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    puts("usage: bench_can [ticks]   (codec and driver cost per tick, 10 motors; default 200000)");
    return 0;
  }
  char *end = NULL;
  long n = argc > 1 ? strtol(argv[1], &end, 10) : 200000;
  if (argc > 2 || (end && (*end || end == argv[1]))) {
    fprintf(stderr, "bench_can: bad argument '%s' (see --help)\n", argv[argc > 2 ? 2 : 1]);
    return 2;
  }
  if (n < 100) { fprintf(stderr, "bench_can: ticks must be >= 100\n"); return 2; }
  double *s = malloc((size_t)n * sizeof *s);
  if (!s) { fprintf(stderr, "bench_can: out of memory\n"); return 1; }
  bench_codec(s, n);
  report("codec: pack 10 commands + parse 10 replies", s, n);
  bench_driver(s, n);
  report("driver: rtc_can_tick, 10 motors, no syscalls", s, n);
  free(s);
  return 0;
}
