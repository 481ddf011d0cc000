/* mit_motor_emu: emulates N MIT-mode motor drivers on one CAN interface.
 *
 * Like the mini-cheetah firmware it sends exactly one reply per command or
 * special frame it receives (reply CAN id = master id, motor id in data[0]),
 * honours enter (FC), exit (FD) and zero (FE), and runs the MIT law
 *   tau = kp (p_des - q) + kd (v_des - qd) + t_ff   (clamped to the range)
 * into a first-order motor: J dqd/dt = tau - b qd.
 *
 * For fault tests one motor can be made silent after it has received a given
 * number of frames (--silent-id, --silent-after).
 *
 * usage: mit_motor_emu --if IFACE --ids 1,2,3 [--type cosmos] [--reply-len 6]
 *        [--master-id 0] [--silent-id ID --silent-after N] [--seconds S]
 *        [--ready-file PATH]   (created once the socket is bound)
 * Exits 0 on SIGTERM/SIGINT or after S seconds, printing one summary line. */
#define _GNU_SOURCE
#include <errno.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <math.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "mitcan.h"

#define EMU_MAX 32

typedef struct {
  int id;
  int enabled;
  mitcan_cmd cmd;
  double q, qd, tau;
  double last_t; /* s, time of the last model step */
  long rx, tx;
} emu_motor;

typedef struct {
  const char *ifname;
  const char *ready_file; /* created once the socket is bound */
  emu_motor m[EMU_MAX];
  int n;
  const mitcan_range *r;
  int reply_len;
  int master_id;
  int silent_id;
  long silent_after;
  double seconds;
  double inertia, damping; /* kg·m², N·m·s/rad */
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
    if (*end || v < 1 || v > 0x7FF || e->n >= EMU_MAX) return -1;
    e->m[e->n++].id = (int)v;
  }
  return e->n > 0 ? 0 : -1;
}

static int parse_args(emu *e, int argc, char **argv) {
  mitcan_actuator type = MITCAN_COSMOS;
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!v) return -1;
    ++i;
    if (!strcmp(a, "--if")) e->ifname = v;
    else if (!strcmp(a, "--ids")) { if (parse_ids(e, v)) return -1; }
    else if (!strcmp(a, "--type")) { if (mitcan_range_find(v, &type)) return -1; }
    else if (!strcmp(a, "--reply-len")) e->reply_len = atoi(v);
    else if (!strcmp(a, "--master-id")) e->master_id = (int)strtol(v, NULL, 0);
    else if (!strcmp(a, "--silent-id")) e->silent_id = atoi(v);
    else if (!strcmp(a, "--silent-after")) e->silent_after = atol(v);
    else if (!strcmp(a, "--seconds")) e->seconds = atof(v);
    else if (!strcmp(a, "--ready-file")) e->ready_file = v;
    else return -1;
  }
  e->r = mitcan_range_get(type);
  if (!e->reply_len) e->reply_len = e->r->reply_len;
  if (!e->ifname || !e->n || e->reply_len < 6 || e->reply_len > 8) return -1;
  return 0;
}

static int open_bus(const emu *e) {
  int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) { perror("mit_motor_emu: socket(PF_CAN)"); return -1; }
  struct can_filter f[EMU_MAX];
  for (int i = 0; i < e->n; ++i) {
    f[i].can_id = (canid_t)e->m[i].id;
    f[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
  }
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f,
                 (socklen_t)(e->n * (int)sizeof f[0])) < 0) {
    perror("mit_motor_emu: setsockopt(CAN_RAW_FILTER)");
    return -1;
  }
  struct sockaddr_can addr = {0};
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)if_nametoindex(e->ifname);
  if (!addr.can_ifindex) { perror("mit_motor_emu: if_nametoindex"); return -1; }
  if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
    perror("mit_motor_emu: bind");
    return -1;
  }
  return fd;
}

static void step_model(const emu *e, emu_motor *m, double dt) {
  const mitcan_range *r = e->r;
  double tau = 0.0;
  if (m->enabled) {
    tau = m->cmd.kp * (m->cmd.p - m->q) + m->cmd.kd * (m->cmd.v - m->qd) + m->cmd.t;
  }
  tau = fmin(fmax(tau, r->t_min), r->t_max);
  m->qd += dt * (tau - e->damping * m->qd) / e->inertia;
  m->qd = fmin(fmax(m->qd, r->v_min), r->v_max);
  m->q = fmin(fmax(m->q + dt * m->qd, r->p_min), r->p_max);
  m->tau = tau;
}

static void on_frame(const emu *e, emu_motor *m, const struct can_frame *f) {
  mitcan_special s = mitcan_special_kind(f->data, f->can_dlc);
  if (s == MITCAN_SPECIAL_ENTER) m->enabled = 1;
  else if (s == MITCAN_SPECIAL_EXIT) m->enabled = 0;
  else if (s == MITCAN_SPECIAL_ZERO) { m->q = 0.0; }
  else if (m->enabled) (void)mitcan_unpack_cmd(e->r, f->data, f->can_dlc, &m->cmd);
}

static int send_reply(const emu *e, int fd, emu_motor *m) {
  mitcan_reply rep = {0};
  rep.id = (uint8_t)m->id;
  rep.len = (uint8_t)e->reply_len;
  rep.p = m->q;
  rep.v = m->qd;
  rep.t = m->tau;
  rep.vbus = 48.0;
  rep.temp_c = 30;
  struct can_frame f;
  memset(&f, 0, sizeof f);
  f.can_id = (canid_t)e->master_id;
  f.can_dlc = (uint8_t)mitcan_pack_reply(e->r, &rep, f.data);
  if (write(fd, &f, sizeof f) != (ssize_t)sizeof f) return -1;
  ++m->tx;
  return 0;
}

static emu_motor *find(emu *e, canid_t id) {
  for (int i = 0; i < e->n; ++i) {
    if ((canid_t)e->m[i].id == id) return &e->m[i];
  }
  return NULL;
}

static void handle(emu *e, int fd, const struct can_frame *f) {
  emu_motor *m = find(e, f->can_id & CAN_SFF_MASK);
  if (!m || f->can_dlc != MITCAN_CMD_LEN) return; /* firmware: commands only */
  double t = now_s(), dt = fmin(t - m->last_t, 0.01);
  m->last_t = t;
  step_model(e, m, dt);
  on_frame(e, m, f);
  ++m->rx;
  if (m->id == e->silent_id && m->rx > e->silent_after) return;
  if (send_reply(e, fd, m) < 0) perror("mit_motor_emu: write");
}

static void summary(const emu *e) {
  long rx = 0, tx = 0;
  for (int i = 0; i < e->n; ++i) { rx += e->m[i].rx; tx += e->m[i].tx; }
  printf("mit_motor_emu %s: %d motors, rx %ld, tx %ld\n", e->ifname, e->n, rx, tx);
  fflush(stdout);
}

int main(int argc, char **argv) {
  static emu e = {.silent_id = -1, .inertia = 0.05, .damping = 0.5};
  if (parse_args(&e, argc, argv)) {
    return die("usage: --if IFACE --ids 1,2,3 [--type NAME] [--reply-len 6|7|8] "
               "[--master-id ID] [--silent-id ID --silent-after N] [--seconds S] "
               "[--ready-file PATH]");
  }
  int fd = open_bus(&e);
  if (fd < 0) return 1;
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
  for (int i = 0; i < e.n; ++i) e.m[i].last_t = t0;
  while (!g_stop && (e.seconds <= 0 || now_s() - t0 < e.seconds)) {
    struct pollfd p = {fd, POLLIN, 0};
    int r = poll(&p, 1, 100);
    if (r < 0 && errno != EINTR) { perror("mit_motor_emu: poll"); return 1; }
    if (r <= 0) continue;
    struct can_frame f;
    ssize_t n = read(fd, &f, sizeof f);
    if (n == (ssize_t)sizeof f) handle(&e, fd, &f);
  }
  summary(&e);
  close(fd);
  return 0;
}
