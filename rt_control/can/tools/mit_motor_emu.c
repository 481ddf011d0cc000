/* mit_motor_emu: emulates N MIT-mode motor drivers on one or more CAN
 * interfaces (a test rig with one board per motor; several buses in one
 * process cost the VM test fewer context switches).
 *
 * Like the mini-cheetah firmware it sends exactly one reply per command or
 * special frame it receives (reply CAN id = master id, motor id in data[0]),
 * honours enter (FC), exit (FD) and zero (FE), and runs the MIT law
 *   tau = kp (p_des - q) + kd (v_des - qd) + t_ff   (clamped to the range)
 * into a first-order motor: J dqd/dt = tau - b qd.
 *
 * Like the firmware, a motor in motor mode that receives no frame for
 * --watchdog-ms (default 25; 0 = off) leaves motor mode by itself: no torque,
 * its replies report torque 0, the summary counts the watchdog exits, and only
 * FC re-enters. The motor logic is mit_emu_model.c (host-tested).
 *
 * For fault tests one motor can be made silent after it has received a given
 * number of frames (--silent-id, --silent-after).
 *
 * Each wake-up drains every pending frame of a bus (recvmmsg) and sends the
 * replies in one sendmmsg, in the order the commands came.
 *
 * usage: mit_motor_emu --if IFACE --ids 1,2,3 [--if IFACE2 --ids 4,5 ...]
 *        [--type cosmos] [--reply-len 6]
 *        [--master-id 0] [--silent-id ID --silent-after N] [--seconds S]
 *        [--watchdog-ms 25]
 *        [--ready-file PATH]   (created once the socket is bound)
 * Exits 0 on SIGTERM/SIGINT or after S seconds, printing one summary line. */
#define _GNU_SOURCE
#include <errno.h>
#include <linux/can.h>
#include <math.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "mit_emu_model.h"
#include "mitcan.h"

#define EMU_MAX 32
#define EMU_BUSES 8
#define EMU_BATCH 32 /* frames read per recvmmsg */

typedef struct {
  int id;
  int bus;
  mit_emu_motor s; /* the board's logic and motor model */
  long rx, tx;
} emu_motor;

typedef struct {
  const char *ifname[EMU_BUSES];
  int fd[EMU_BUSES];
  int n_buses;
  const char *ready_file; /* created once the sockets are bound */
  emu_motor m[EMU_MAX];
  int n;
  mit_emu_params p; /* range, inertia, damping, watchdog */
  int reply_len;
  int master_id;
  int silent_id;
  long silent_after;
  double seconds;
} emu;

static volatile sig_atomic_t g_stop;
static void on_signal(int s) { (void)s; g_stop = 1; }

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int die(const char *what) {
  fprintf(stderr, "mit_motor_emu: %s\n", what);
  return 2;
}

static int parse_ids(emu *e, const char *s) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", s);
  for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
    char *end;
    long v = strtol(tok, &end, 0);
    if (*end || v < 1 || v > 0x7FF || e->n >= EMU_MAX || e->n_buses < 1) return -1;
    e->m[e->n].bus = e->n_buses - 1;
    e->m[e->n++].id = (int)v;
  }
  return e->n > 0 ? 0 : -1;
}

/* A whole or decimal number in [lo, hi] (0x.. accepted); -1 for anything else. */
static int num(const char *v, double lo, double hi, double *out) {
  char *end = NULL;
  errno = 0;
  const double x = (!strncmp(v, "0x", 2) || !strncmp(v, "0X", 2)) ? (double)strtol(v, &end, 16)
                                                                   : strtod(v, &end);
  if (errno || end == v || *end || !isfinite(x) || x < lo || x > hi) return -1;
  *out = x;
  return 0;
}

static int parse_args(emu *e, int argc, char **argv) {
  double x;
  mitcan_actuator type = MITCAN_COSMOS;
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!v) return -1;
    ++i;
    if (!strcmp(a, "--if")) {
      if (e->n_buses >= EMU_BUSES) return -1;
      e->ifname[e->n_buses++] = v;
    }
    else if (!strcmp(a, "--ids")) { if (parse_ids(e, v)) return -1; }
    else if (!strcmp(a, "--type")) { if (mitcan_range_find(v, &type)) return -1; }
    else if (!strcmp(a, "--reply-len")) { if (num(v, 6, 8, &x)) return -1; e->reply_len = (int)x; }
    else if (!strcmp(a, "--master-id")) { if (num(v, 0, 0x7ff, &x)) return -1; e->master_id = (int)x; }
    else if (!strcmp(a, "--silent-id")) { if (num(v, -1, 127, &x)) return -1; e->silent_id = (int)x; }
    else if (!strcmp(a, "--silent-after")) { if (num(v, 0, 1e12, &x)) return -1; e->silent_after = (long)x; }
    else if (!strcmp(a, "--seconds")) { if (num(v, 0, 1e6, &x)) return -1; e->seconds = x; }
    else if (!strcmp(a, "--ready-file")) e->ready_file = v;
    else if (!strcmp(a, "--watchdog-ms")) { if (num(v, 0, 1e4, &x)) return -1; e->p.watchdog_s = 1e-3 * x; }
    else return -1;
  }
  e->p.r = mitcan_range_get(type);
  if (!e->reply_len) e->reply_len = e->p.r->reply_len;
  if (!e->n_buses || !e->n || e->reply_len < 6 || e->reply_len > 8) return -1;
  for (int b = 0; b < e->n_buses; ++b) {
    int k = 0;
    for (int i = 0; i < e->n; ++i) k += e->m[i].bus == b;
    if (!k) return -1; /* every --if needs its --ids */
  }
  return 0;
}

static int open_bus(const emu *e, int b) {
  int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
  if (fd < 0) { perror("mit_motor_emu: socket(PF_CAN)"); return -1; }
  struct can_filter f[EMU_MAX];
  int nf = 0;
  for (int i = 0; i < e->n; ++i) {
    if (e->m[i].bus != b) continue;
    f[nf].can_id = (canid_t)e->m[i].id;
    f[nf++].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f,
                 (socklen_t)(nf * (int)sizeof f[0])) < 0) {
    perror("mit_motor_emu: setsockopt(CAN_RAW_FILTER)");
    return -1;
  }
  struct sockaddr_can addr = {0};
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)if_nametoindex(e->ifname[b]);
  if (!addr.can_ifindex) { perror("mit_motor_emu: if_nametoindex"); return -1; }
  if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
    perror("mit_motor_emu: bind");
    return -1;
  }
  return fd;
}

static emu_motor *find(emu *e, int b, canid_t id) {
  for (int i = 0; i < e->n; ++i) {
    if (e->m[i].bus == b && (canid_t)e->m[i].id == id) return &e->m[i];
  }
  return NULL;
}

/* One received frame; returns 1 and fills *reply if the motor answers. */
static int handle(emu *e, int b, const struct can_frame *f, struct can_frame *reply) {
  emu_motor *m = find(e, b, f->can_id & CAN_SFF_MASK);
  if (!m || !mit_emu_frame(&e->p, &m->s, f->data, f->can_dlc, now_s())) return 0;
  ++m->rx;
  if (m->id == e->silent_id && m->rx > e->silent_after) return 0;
  memset(reply, 0, sizeof *reply);
  reply->can_id = (canid_t)e->master_id;
  reply->can_dlc = (uint8_t)mit_emu_reply(&e->p, &m->s, m->id, e->reply_len, reply->data);
  ++m->tx;
  return 1;
}

/* Drains bus b and answers every command in one sendmmsg. */
static int serve_bus(emu *e, int b) {
  static struct can_frame in[EMU_BATCH], out[EMU_BATCH];
  static struct iovec iv_in[EMU_BATCH], iv_out[EMU_BATCH];
  static struct mmsghdr mm_in[EMU_BATCH], mm_out[EMU_BATCH];
  for (;;) {
    for (int k = 0; k < EMU_BATCH; ++k) {
      iv_in[k] = (struct iovec){&in[k], sizeof in[k]};
      memset(&mm_in[k], 0, sizeof mm_in[k]);
      mm_in[k].msg_hdr.msg_iov = &iv_in[k];
      mm_in[k].msg_hdr.msg_iovlen = 1;
    }
    int n = recvmmsg(e->fd[b], mm_in, EMU_BATCH, MSG_DONTWAIT, NULL);
    if (n < 0) return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
    int r = 0;
    for (int k = 0; k < n; ++k) {
      if (mm_in[k].msg_len != sizeof in[k] || !handle(e, b, &in[k], &out[r])) continue;
      iv_out[r] = (struct iovec){&out[r], sizeof out[r]};
      memset(&mm_out[r], 0, sizeof mm_out[r]);
      mm_out[r].msg_hdr.msg_iov = &iv_out[r];
      mm_out[r].msg_hdr.msg_iovlen = 1;
      ++r;
    }
    for (int sent = 0; sent < r;) {
      int w = sendmmsg(e->fd[b], mm_out + sent, (unsigned)(r - sent), 0);
      if (w <= 0) { perror("mit_motor_emu: sendmmsg"); break; }
      sent += w;
    }
    if (n < EMU_BATCH) return 0;
  }
}

static void summary(const emu *e) {
  long rx = 0, tx = 0, wd = 0;
  for (int i = 0; i < e->n; ++i) { rx += e->m[i].rx; tx += e->m[i].tx; wd += e->m[i].s.watchdog_trips; }
  printf("mit_motor_emu %s%s: %d motors, rx %ld, tx %ld, watchdog exits %ld\n", e->ifname[0],
         e->n_buses > 1 ? " and more" : "", e->n, rx, tx, wd);
  fflush(stdout);
}

int main(int argc, char **argv) {
  static emu e = {.silent_id = -1,
                  .p = {.inertia = 0.05, .damping = 0.5, .watchdog_s = MIT_EMU_DEFAULT_WATCHDOG_S}};
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    puts("usage: mit_motor_emu --if IFACE --ids 1,2,3 [--if IFACE --ids ...] [--type NAME] "
         "[--reply-len 6|7|8] [--master-id ID] [--silent-id ID --silent-after N] [--seconds S] "
         "[--watchdog-ms MS] [--ready-file PATH]");
    return 0;
  }
  if (parse_args(&e, argc, argv)) {
    return die("usage: --if IFACE --ids 1,2,3 [--if IFACE --ids ...] [--type NAME] [--reply-len 6|7|8] "
               "[--master-id ID] [--silent-id ID --silent-after N] [--seconds S] "
               "[--ready-file PATH] [--watchdog-ms MS]");
  }
  for (int b = 0; b < e.n_buses; ++b) {
    if ((e.fd[b] = open_bus(&e, b)) < 0) return 1;
  }
  if (e.ready_file) {
    FILE *rf = fopen(e.ready_file, "w");
    if (!rf) { perror("mit_motor_emu: --ready-file"); return 1; }
    fclose(rf);
  }
  struct sigaction sa = {0};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGINT, &sa, NULL);
  const double t0 = now_s();
  for (int i = 0; i < e.n; ++i) mit_emu_motor_init(&e.m[i].s, t0);
  struct pollfd p[EMU_BUSES];
  for (int b = 0; b < e.n_buses; ++b) p[b] = (struct pollfd){e.fd[b], POLLIN, 0};
  while (!g_stop && (e.seconds <= 0 || now_s() - t0 < e.seconds)) {
    /* Wake at least every 5 ms: the watchdog runs without frames too. */
    int r = poll(p, (nfds_t)e.n_buses, 5);
    if (r < 0 && errno != EINTR) { perror("mit_motor_emu: poll"); return 1; }
    for (int b = 0; r > 0 && b < e.n_buses; ++b) {
      if ((p[b].revents & POLLIN) && serve_bus(&e, b) < 0) {
        perror("mit_motor_emu: recvmmsg");
        return 1;
      }
    }
    const double t = now_s();
    for (int i = 0; i < e.n; ++i) mit_emu_watchdog(&e.p, &e.m[i].s, t);
  }
  summary(&e);
  for (int b = 0; b < e.n_buses; ++b) close(e.fd[b]);
  return 0;
}
