/* can_vmtest: the hardware-in-loop cases, run inside the VM on real vcan.
 *
 *   can_vmtest run CASE --bus vcan0:1,2,3 [--bus ...] [--seconds S]
 *       [--rate HZ] [--miss-ticks N] [--lockstep-ms MS] [--silent-id ID]
 *       [--inject-at SEC]
 *       [--expect-badlen N] [--expect-unknown N] [--expect-malformed N]
 *       [-- INJECT-COMMAND ARGS...]
 *       [--expect-rate HZ]
 *   can_vmtest check-dump CASE FILE --bus ... [--expect-safe [--expect-off ID,ID]]
 *   can_vmtest sched fifo:PRIO|idle -- PROGRAM ARGS...   (busybox has no chrt)
 *   can_vmtest sched fifo:PRIO|idle --pid PID        (e.g. ksoftirqd/0)
 *
 * With --lockstep-ms 0 the loop is real time: absolute 1/rate deadlines
 * (clock_nanosleep TIMER_ABSTIME) and no waiting for replies; a wake-up half a
 * period or more late skips grid points (counted), so ticks never bunch up.
 * --warmup N lockstep ticks come first; --fifo PRIO runs the loop SCHED_FIFO
 * with memory locked.
 *
 * CASE is stream, silent, malformed or busoff. Motor i (in --bus order) gets a
 * deterministic command pattern, so that check-dump can decode the frames
 * candump captured and compare each with what the driver was asked to send.
 * --expect-rate HZ (stream): FAIL unless every grid point was ticked (no late
 * wake-up, none skipped) and the achieved rate is >= 0.999 HZ. The script runs
 * it under qemu's instruction-counted clock (-icount), where it checks the
 * driver's 1 ms schedule, deadlines and miss rule at 1 kHz of GUEST time,
 * deterministically; it says nothing about the host's wall-clock latency.
 *
 * --expect-safe (check-dump): once a fault latched, the safe state only: the
 * motors named by --expect-off get FD (off) every tick, every other motor the
 * damping command (kp 0, kd = the driver's damp_kd, tau_ff 0).
 * Prints "VMTEST PASS CASE ..." or "VMTEST FAIL CASE reason" and exits 0/1. */
#define _GNU_SOURCE
#include <errno.h>
#include <linux/can/error.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "rtc_can.h"

#define PI 3.14159265358979323846
#define TYPE MITCAN_COSMOS

typedef struct {
  const char *mode, *name, *dump;
  rtc_can_cfg cfg;
  double seconds, inject_at;
  double lockstep_ms; /* > 0: after each tick wait up to this long for replies */
  int silent_id, expect_safe;
  int fifo; /* > 0: SCHED_FIFO priority of the loop */
  long warmup; /* real time: lockstep ticks before the timed loop */
  long expect_badlen, expect_unknown, expect_malformed;
  double expect_rate; /* > 0 (stream): assert this rate, no grid point skipped */
  int n_off;
  int off_id[RTC_CAN_MAX_MOTORS]; /* check-dump --expect-off */
  char **inject_argv;
} opts;

/* The command pattern of motor i at command number n. */
static void pattern(int i, long n, mitcan_cmd *c) {
  c->p = 0.5 * sin(2.0 * PI * (double)n / 1000.0 + 0.3 * i);
  c->v = 0.1 * cos(2.0 * PI * (double)n / 1000.0 + 0.3 * i);
  c->kp = 30.0;
  c->kd = 1.0;
  c->t = 20.0 * sin(2.0 * PI * (double)n / 500.0 + 0.6 * i);
}

static int result(const char *name, int ok, const char *why) {
  printf("VMTEST %s %s %s\n", ok ? "PASS" : "FAIL", name, why);
  fflush(stdout);
  return ok ? 0 : 1;
}

static int add_bus(rtc_can_cfg *c, const char *spec) {
  const char *colon = strchr(spec, ':');
  if (!colon || colon == spec || colon - spec >= RTC_CAN_IFNAMSIZ ||
      c->n_buses >= RTC_CAN_MAX_BUSES) return -1;
  int b = c->n_buses++;
  memcpy(c->bus[b].ifname, spec, (size_t)(colon - spec));
  c->bus[b].bitrate = 1000000;
  char buf[128];
  snprintf(buf, sizeof buf, "%s", colon + 1);
  for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
    if (c->n_motors >= RTC_CAN_MAX_MOTORS) return -1;
    rtc_can_motor_cfg *m = &c->motor[c->n_motors++];
    m->bus = (uint8_t)b;
    m->id = (uint16_t)atoi(t);
    m->type = TYPE;
  }
  return 0;
}

static int parse(opts *o, int argc, char **argv) {
  if (argc < 3) return -1;
  o->mode = argv[1];
  o->name = argv[2];
  int i = 3;
  if (!strcmp(o->mode, "check-dump")) {
    if (argc < 4) return -1;
    o->dump = argv[i++];
  }
  for (; i < argc; ++i) {
    const char *a = argv[i];
    if (!strcmp(a, "--")) { o->inject_argv = &argv[i + 1]; break; }
    if (!strcmp(a, "--expect-safe")) { o->expect_safe = 1; continue; }
    if (i + 1 >= argc) return -1;
    const char *v = argv[++i];
    if (!strcmp(a, "--bus")) { if (add_bus(&o->cfg, v)) return -1; }
    else if (!strcmp(a, "--seconds")) o->seconds = atof(v);
    else if (!strcmp(a, "--rate")) o->cfg.rate_hz = atof(v);
    else if (!strcmp(a, "--miss-ticks")) o->cfg.miss_ticks = atoi(v);
    else if (!strcmp(a, "--silent-id")) o->silent_id = atoi(v);
    else if (!strcmp(a, "--inject-at")) o->inject_at = atof(v);
    else if (!strcmp(a, "--lockstep-ms")) o->lockstep_ms = atof(v);
    else if (!strcmp(a, "--fifo")) o->fifo = atoi(v);
    else if (!strcmp(a, "--warmup")) o->warmup = atol(v);
    else if (!strcmp(a, "--expect-badlen")) o->expect_badlen = atol(v);
    else if (!strcmp(a, "--expect-unknown")) o->expect_unknown = atol(v);
    else if (!strcmp(a, "--expect-malformed")) o->expect_malformed = atol(v);
    else if (!strcmp(a, "--expect-rate")) o->expect_rate = atof(v);
    else if (!strcmp(a, "--expect-off")) {
      char buf[128];
      snprintf(buf, sizeof buf, "%s", v);
      for (char *t = strtok(buf, ","); t && o->n_off < RTC_CAN_MAX_MOTORS; t = strtok(NULL, ","))
        o->off_id[o->n_off++] = atoi(t);
    }
    else return -1;
  }
  return o->cfg.n_motors > 0 ? 0 : -1;
}

static void ts_add(struct timespec *t, long ns) {
  t->tv_nsec += ns;
  while (t->tv_nsec >= 1000000000L) { t->tv_nsec -= 1000000000L; ++t->tv_sec; }
}

static double ts_diff(const struct timespec *a, const struct timespec *b) {
  return (double)(a->tv_sec - b->tv_sec) + 1e-9 * (double)(a->tv_nsec - b->tv_nsec);
}

static pid_t spawn(char **argv) {
  pid_t p = fork();
  if (p == 0) {
    execv(argv[0], argv);
    _exit(127);
  }
  return p;
}

/* Motors without a latched fault whose latest frame is still unanswered. */
static int awaited(rtc_can *d) {
  rtc_can_receive(d);
  int n = 0;
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    n += d->motor[i].outstanding > 0 && !d->motor[i].st.faults;
  }
  return n;
}

/* Lockstep: poll the buses until every healthy motor has answered or max_ms
 * passed. A silent motor thus costs max_ms per tick until its fault latches. */
static void await_replies(rtc_can *d, double max_ms) {
  struct pollfd p[RTC_CAN_MAX_BUSES];
  struct timespec t0, now;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  for (int b = 0; b < d->cfg.n_buses; ++b) {
    p[b].fd = rtc_can_fd(d, b);
    p[b].events = POLLIN;
  }
  while (awaited(d) > 0) {
    clock_gettime(CLOCK_MONOTONIC, &now);
    double left = max_ms - 1e3 * ts_diff(&now, &t0);
    if (left <= 0) return;
    poll(p, (nfds_t)d->cfg.n_buses, (int)ceil(left));
  }
}

#define MAX_TICKS 200000 /* wake-up latencies kept for the percentiles */

typedef struct {
  double wall_s; /* duration of the command loop, s */
  long ticks, overruns;
  long skipped;  /* real time: grid points skipped after a late wake-up */
  long warmup;   /* lockstep ticks before the timed loop */
  long n_lat;
  float lat_us[MAX_TICKS]; /* real time: wake-up minus deadline, us */
  uint32_t max_miss;
  uint64_t first_fault_tick;
  uint32_t first_faults;
  int inject_rc, inject_done;
} run_log;

/* Sleeps to the next grid point (real time) or the next period after the last
 * wake-up (lockstep, which waits for replies anyway). */
static void wait_next(const opts *o, run_log *lg, struct timespec *next, long period) {
  struct timespec now;
  ts_add(next, period);
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, next, NULL);
  clock_gettime(CLOCK_MONOTONIC, &now);
  const double late = ts_diff(&now, next);
  if (o->lockstep_ms > 0) {
    if (late > 1e-9 * (double)period) { ++lg->overruns; *next = now; }
    return;
  }
  if (lg->n_lat < MAX_TICKS) lg->lat_us[lg->n_lat++] = (float)(1e6 * late);
  /* Late by half a period or more: skip grid points, so that ticks are never
   * closer than half a period (no catch-up bursts). */
  if (late >= 0.5e-9 * (double)period) {
    const long k = (long)(late * 1e9 / (double)period + 0.5);
    ++lg->overruns;
    lg->skipped += k;
    ts_add(next, k * period);
  }
}

/* Command number n of the pattern to every motor; tracks faults and misses. */
static void command_tick(rtc_can *d, run_log *lg, long n, rtc_can_meas *meas) {
  double tau[RTC_CAN_MAX_MOTORS], q[RTC_CAN_MAX_MOTORS], qd[RTC_CAN_MAX_MOTORS],
      kp[RTC_CAN_MAX_MOTORS], kd[RTC_CAN_MAX_MOTORS];
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    mitcan_cmd c;
    pattern(i, n, &c);
    q[i] = c.p; qd[i] = c.v; kp[i] = c.kp; kd[i] = c.kd; tau[i] = c.t;
  }
  uint32_t f = rtc_can_tick(d, tau, q, qd, kp, kd, meas);
  if (f && !lg->first_faults) { lg->first_faults = f; lg->first_fault_tick = d->tick; }
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    if (d->motor[i].miss > lg->max_miss) lg->max_miss = d->motor[i].miss;
  }
}

/* The fixed-rate loop: zero and enable (each confirmed by every motor's
 * reply), in real time first a lockstep warm-up (TCG translates code on first
 * use, so the first ticks are slow), then commands for o->seconds, then
 * disable and drain. */
static void stream(rtc_can *d, const opts *o, run_log *lg) {
  const long period = (long)(1e9 / o->cfg.rate_hz), n_grid = (long)(o->seconds * o->cfg.rate_hz);
  const double confirm_ms = o->lockstep_ms > 0 ? o->lockstep_ms : 1000.0;
  rtc_can_meas meas[RTC_CAN_MAX_MOTORS];
  pid_t child = -1;
  struct timespec t0, next, now;
  rtc_can_request_seq(d, RTC_CAN_REQ_ZERO); /* FE while disabled, then FC */
  rtc_can_tick(d, NULL, NULL, NULL, NULL, NULL, meas);
  await_replies(d, confirm_ms);
  rtc_can_request_seq(d, RTC_CAN_REQ_ENABLE);
  rtc_can_tick(d, NULL, NULL, NULL, NULL, NULL, meas);
  await_replies(d, confirm_ms);
  long n = 0;
  for (; o->lockstep_ms <= 0 && n < o->warmup; ++n) {
    command_tick(d, lg, n, meas);
    await_replies(d, confirm_ms);
  }
  lg->warmup = n;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  next = t0;
  /* The injector (cansend under TCG is slow) must finish inside the run, and
   * 0.2 s more of ticks must follow it. */
  long until = n_grid;
  int injecting = 0;
  for (; lg->ticks + lg->skipped < until || injecting; ++n) {
    wait_next(o, lg, &next, period);
    clock_gettime(CLOCK_MONOTONIC, &now);
    command_tick(d, lg, n, meas);
    if (o->inject_argv && child < 0 && ts_diff(&now, &t0) >= o->inject_at) {
      child = spawn(o->inject_argv);
      injecting = child > 0;
    }
    int st = 0;
    if (injecting && waitpid(child, &st, WNOHANG) == child) {
      injecting = 0;
      lg->inject_done = 1;
      lg->inject_rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
      const long after = lg->ticks + lg->skipped + (long)(0.2 * o->cfg.rate_hz);
      if (after > until) until = after;
    }
    ++lg->ticks;
    if (o->lockstep_ms > 0) await_replies(d, o->lockstep_ms);
  }
  clock_gettime(CLOCK_MONOTONIC, &now);
  lg->wall_s = ts_diff(&now, &t0);
  /* One more tick on the grid reads the last commands' replies. */
  wait_next(o, lg, &next, period);
  rtc_can_request_seq(d, RTC_CAN_REQ_DISABLE);
  rtc_can_tick(d, NULL, NULL, NULL, NULL, NULL, meas);
  for (int k = 0; k < 50 && rtc_can_outstanding(d); ++k) {
    usleep(2000);
    rtc_can_tick(d, NULL, NULL, NULL, NULL, NULL, meas);
  }
  if (child > 0 && !lg->inject_done) {
    int st = 0;
    waitpid(child, &st, 0);
    lg->inject_rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
  }
}

static int cmp_float(const void *a, const void *b) {
  const float x = *(const float *)a, y = *(const float *)b;
  return (x > y) - (x < y);
}

/* Wake-up latency percentiles (sorts lg->lat_us). */
static void print_jitter(const char *name, run_log *lg, long period_us) {
  if (lg->n_lat == 0) return;
  qsort(lg->lat_us, (size_t)lg->n_lat, sizeof lg->lat_us[0], cmp_float);
  const long n = lg->n_lat;
  long over_half = 0;
  for (long i = 0; i < n; ++i) over_half += lg->lat_us[i] > 0.5f * (float)period_us;
  printf("VMTEST INFO %s wake-up latency (actual minus deadline) over %ld ticks: p50 %.0f us, "
         "p90 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us; %ld ticks woke more than half a "
         "period late, %ld grid points skipped after %ld late wake-ups\n", name, n,
         lg->lat_us[n / 2], lg->lat_us[n * 9 / 10], lg->lat_us[n * 99 / 100],
         lg->lat_us[n * 999 / 1000], lg->lat_us[n - 1], over_half, lg->skipped, lg->overruns);
}

static void totals(const rtc_can *d, rtc_can_bus_stats *t) {
  memset(t, 0, sizeof *t);
  for (int b = 0; b < d->cfg.n_buses; ++b) {
    const rtc_can_bus_stats *s = &d->bus[b].st;
    t->tx += s->tx; t->tx_fail += s->tx_fail; t->rx += s->rx;
    t->rx_reply += s->rx_reply; t->rx_badlen += s->rx_badlen;
    t->rx_unknown += s->rx_unknown; t->rx_malformed += s->rx_malformed;
    t->err_frames += s->err_frames; t->kernel_drops += s->kernel_drops;
    t->err_classes |= s->err_classes;
  }
}

static void print_stats(const char *name, const rtc_can *d, const run_log *lg) {
  rtc_can_bus_stats t;
  totals(d, &t);
  printf("VMTEST INFO %s %s at %.0f Hz commanded: %ld ticks in %.2f s wall (%.0f Hz achieved), "
         "%ld ticks late by %s\n", name,
         lg->n_lat ? "REAL TIME (absolute deadlines, no waiting for replies)"
                   : "LOCKSTEP (each tick waits for the last replies)",
         d->cfg.rate_hz, lg->ticks, lg->wall_s, lg->ticks / lg->wall_s, lg->overruns,
         lg->n_lat ? "half a period or more" : "more than a period");
  if (lg->warmup) {
    printf("VMTEST INFO %s after zero + enable and %ld warm-up ticks in lockstep\n", name, lg->warmup);
  }
  printf("VMTEST INFO %s tx %llu tx_fail %llu rx %llu "
         "replies %llu lost %llu badlen %llu unknown %llu malformed %llu "
         "err_frames %llu kernel_drops %u max_miss %u faults 0x%x warns 0x%x\n",
         name, (unsigned long long)t.tx,
         (unsigned long long)t.tx_fail, (unsigned long long)t.rx,
         (unsigned long long)t.rx_reply,
         (unsigned long long)rtc_can_outstanding(d),
         (unsigned long long)t.rx_badlen, (unsigned long long)t.rx_unknown,
         (unsigned long long)t.rx_malformed, (unsigned long long)t.err_frames,
         t.kernel_drops, lg->max_miss, d->faults, d->warns);
  for (uint32_t bit = 1; bit; bit <<= 1) {
    if (d->faults & bit) {
      printf("VMTEST INFO %s fault reported: %s\n", name, rtc_can_fault_name(bit));
    }
  }
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    const rtc_can_motor_stats *m = &d->motor[i].st;
    if (m->faults) {
      printf("VMTEST INFO %s motor %d (id %u) faults 0x%x latched at tick %llu, "
             "oldest unanswered command sent at tick %llu, last reply read at tick %llu\n",
             name, i, d->cfg.motor[i].id, m->faults, (unsigned long long)m->fault_tick,
             (unsigned long long)m->fault_unanswered_tick,
             (unsigned long long)m->fault_last_reply_tick);
    }
  }
  fflush(stdout);
}

static int check_clean(const rtc_can *d, char *why, size_t n) {
  rtc_can_bus_stats t;
  totals(d, &t);
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    const rtc_can_motor_stats *m = &d->motor[i].st;
    if (m->rx_reply != m->tx_cmd) {
      snprintf(why, n, "motor %d: %llu frames sent, %llu replies", i,
               (unsigned long long)m->tx_cmd, (unsigned long long)m->rx_reply);
      return 0;
    }
  }
  if (d->faults || rtc_can_outstanding(d) || t.tx_fail) {
    snprintf(why, n, "faults 0x%x, %llu replies lost, %llu failed writes", d->faults,
             (unsigned long long)rtc_can_outstanding(d), (unsigned long long)t.tx_fail);
    return 0;
  }
  return 1;
}

static int judge(const opts *o, const rtc_can *d, const run_log *lg) {
  char why[512] = "";
  rtc_can_bus_stats t;
  totals(d, &t);
  int ok = 1;
  if (!strcmp(o->name, "stream")) {
    ok = check_clean(d, why, sizeof why) &&
         t.rx_badlen + t.rx_unknown + t.rx_malformed == 0;
    if (ok && lg->n_lat) {
      const double hz = lg->ticks / lg->wall_s;
      snprintf(why, sizeof why, "REAL TIME, %.0f Hz commanded, %.0f Hz achieved: %ld ticks x %d "
               "motors in %.1f s, 0 lost replies, every reply within %u ticks (limit %d)",
               d->cfg.rate_hz, hz, lg->ticks, d->cfg.n_motors, lg->wall_s, lg->max_miss + 1,
               d->cfg.miss_ticks);
      if (o->expect_rate > 0 && (lg->skipped > 0 || lg->overruns > 0 || hz < 0.999 * o->expect_rate)) {
        ok = 0;
        snprintf(why, sizeof why, "%.0f Hz asserted, %.1f Hz achieved in guest time: %ld grid points "
                 "skipped after %ld late wake-ups (of %ld ticks)", o->expect_rate, hz, lg->skipped,
                 lg->overruns, lg->ticks);
      } else if (o->expect_rate > 0) {
        char tail[160];
        snprintf(tail, sizeof tail, "; ASSERTED %.0f Hz of guest time (icount), no grid point "
                 "skipped: the logic at 1 kHz, not the host's wall-clock latency", o->expect_rate);
        strncat(why, tail, sizeof why - strlen(why) - 1);
      }
      if (hz < 0.95 * d->cfg.rate_hz) {
        printf("VMTEST INFO %s: %.0f Hz real time NOT sustained in this VM: %.0f Hz achieved, "
               "%ld grid points skipped (late wake-ups; TCG on a shared host)\n", o->name,
               d->cfg.rate_hz, hz, lg->skipped);
      }
    } else if (ok) {
      snprintf(why, sizeof why, "LOCKSTEP, %ld ticks x %d motors, 0 lost replies", lg->ticks,
               d->cfg.n_motors);
    }
  } else if (!strcmp(o->name, "malformed")) {
    ok = lg->inject_rc == 0 && check_clean(d, why, sizeof why) &&
         (long)t.rx_badlen == o->expect_badlen && (long)t.rx_unknown == o->expect_unknown &&
         (long)t.rx_malformed == o->expect_malformed;
    if (ok || !why[0]) {
      snprintf(why, sizeof why, "badlen %llu/%ld unknown %llu/%ld malformed %llu/%ld, injector rc %d, "
               "control unaffected", (unsigned long long)t.rx_badlen, o->expect_badlen,
               (unsigned long long)t.rx_unknown, o->expect_unknown,
               (unsigned long long)t.rx_malformed, o->expect_malformed, lg->inject_rc);
    }
  } else if (!strcmp(o->name, "silent")) {
    int s = -1;
    for (int i = 0; i < d->cfg.n_motors; ++i) if (d->cfg.motor[i].id == o->silent_id) s = i;
    const rtc_can_motor_stats *m = s >= 0 ? &d->motor[s].st : NULL;
    uint64_t lag = m ? m->fault_tick - m->fault_unanswered_tick : 0;
    ok = m && (m->faults & RTC_CAN_MFAULT_NO_REPLY) && lag <= 3 &&
         lg->first_faults == RTC_CAN_FAULT_NO_REPLY && lg->first_fault_tick == m->fault_tick;
    snprintf(why, sizeof why, "motor id %d: fault latched %llu ticks after its first unanswered "
             "command (limit 3), first fault mask 0x%x", o->silent_id, (unsigned long long)lag,
             lg->first_faults);
  } else if (!strcmp(o->name, "busoff")) {
    ok = lg->inject_rc == 0 && (lg->first_faults & RTC_CAN_FAULT_BUS_OFF) &&
         (t.err_classes & CAN_ERR_BUSOFF) && t.err_frames >= 1;
    snprintf(why, sizeof why, "first fault mask 0x%x at tick %llu, %llu error frames, injector rc %d",
             lg->first_faults, (unsigned long long)lg->first_fault_tick,
             (unsigned long long)t.err_frames, lg->inject_rc);
  } else {
    return result(o->name, 0, "unknown case");
  }
  return result(o->name, ok, why);
}

static int run(const opts *o) {
  rtc_can d;
  char msg[256];
  if (rtc_can_init(&d, &o->cfg, &rtc_can_socketcan_ops, NULL, msg, sizeof msg) != RTC_CAN_OK) {
    return result(o->name, 0, msg);
  }
  if (o->fifo > 0) {
    struct sched_param sp = {.sched_priority = o->fifo};
    if (sched_setscheduler(0, SCHED_FIFO, &sp) || mlockall(MCL_CURRENT | MCL_FUTURE)) {
      return result(o->name, 0, "SCHED_FIFO or mlockall failed");
    }
  }
  static run_log lg;
  stream(&d, o, &lg);
  print_stats(o->name, &d, &lg);
  print_jitter(o->name, &lg, (long)(1e6 / o->cfg.rate_hz));
  int rc = judge(o, &d, &lg);
  rtc_can_close(&d);
  return rc;
}


/* ---- check-dump: decode what candump -L captured ---- */

typedef struct {
  long frames, cmds, mismatches, zeros;
  long damps;           /* safe state: damping commands */
  long offs;            /* FD frames after the first command */
  long cmd_after_safe;  /* pattern commands after the safe state began */
  int first_zero, second_enter, last_special;
} dump_motor;

static int motor_of(const rtc_can_cfg *c, const char *ifname, unsigned id) {
  for (int i = 0; i < c->n_motors; ++i) {
    if (c->motor[i].id == id && !strcmp(c->bus[c->motor[i].bus].ifname, ifname)) return i;
  }
  return -1;
}

static int parse_dump_line(const char *line, char ifname[32], unsigned *id,
                           uint8_t data[8], int *len) {
  char frame[128];
  if (sscanf(line, "(%*[^)]) %31s %127s", ifname, frame) != 2) return -1;
  char *hash = strchr(frame, '#');
  if (!hash || hash - frame != 3 || hash[1] == 'R') return -1; /* SFF data only */
  *hash = '\0';
  *id = (unsigned)strtoul(frame, NULL, 16);
  const char *h = hash + 1;
  *len = 0;
  while (h[0] && h[1] && *len < 8) {
    unsigned b;
    if (sscanf(h, "%2x", &b) != 1) return -1;
    data[(*len)++] = (uint8_t)b;
    h += 2;
  }
  return 0;
}

static int is_zero_torque(const uint8_t *data) {
  uint8_t z[8];
  mitcan_pack_zero_torque(mitcan_range_get(TYPE), z);
  return memcmp(z, data, 8) == 0;
}

static int matches_pattern(int i, long n, const uint8_t *data) {
  const mitcan_range *r = mitcan_range_get(TYPE);
  mitcan_cmd want, got;
  pattern(i, n, &want);
  mitcan_unpack_cmd(r, data, 8, &got);
  const double h = 0.5 * 1.0001;
  return fabs(got.p - want.p) <= h * (r->p_max - r->p_min) / 65535.0 &&
         fabs(got.v - want.v) <= h * (r->v_max - r->v_min) / 4095.0 &&
         fabs(got.kp - want.kp) <= h * (r->kp_max - r->kp_min) / 4095.0 &&
         fabs(got.kd - want.kd) <= h * (r->kd_max - r->kd_min) / 4095.0 &&
         fabs(got.t - want.t) <= h * (r->t_max - r->t_min) / 4095.0;
}

/* The driver's safe-state damping command: kp 0, kd = damp_kd, tau_ff 0. */
static int is_damping(const rtc_can_cfg *c, const uint8_t *data) {
  const mitcan_range *r = mitcan_range_get(TYPE);
  mitcan_cmd got;
  mitcan_unpack_cmd(r, data, 8, &got);
  return got.kp == 0.0 && fabs(got.kd - c->damp_kd) <= 0.5001 * (r->kd_max - r->kd_min) / 4095.0 &&
         fabs(got.t) <= 0.5001 * (r->t_max - r->t_min) / 4095.0;
}

static void dump_frame(const rtc_can_cfg *c, dump_motor *m, int i, const uint8_t *data, int len) {
  mitcan_special s = mitcan_special_kind(data, (size_t)len);
  if (m->frames == 0) m->first_zero = s == MITCAN_SPECIAL_ZERO;
  if (m->frames == 1) m->second_enter = s == MITCAN_SPECIAL_ENTER;
  ++m->frames;
  m->last_special = s;
  if (s == MITCAN_SPECIAL_EXIT && m->cmds > 0) ++m->offs;
  if (s != MITCAN_SPECIAL_NONE || len != 8) return;
  if (is_zero_torque(data)) { ++m->zeros; return; }
  if (is_damping(c, data)) { ++m->damps; return; }
  if (m->damps || m->offs) ++m->cmd_after_safe;
  if (!matches_pattern(i, m->cmds++, data)) ++m->mismatches;
}

static int expected_off(const opts *o, int i) {
  for (int k = 0; k < o->n_off; ++k) if (o->off_id[k] == o->cfg.motor[i].id) return 1;
  return 0;
}

static int judge_dump(const opts *o, const dump_motor *dm) {
  char why[512];
  const char *name = "candump";
  for (int i = 0; i < o->cfg.n_motors; ++i) {
    const dump_motor *m = &dm[i];
    /* Safe state: an expected-off motor gets FD every tick (>= 2 with the final
     * disable) and no damping; the others damping, and only the final FD. */
    const int off = expected_off(o, i);
    int ok = m->first_zero && m->second_enter && m->last_special == MITCAN_SPECIAL_EXIT &&
             m->cmds > 0 && m->mismatches == 0 && m->zeros == 0 && m->cmd_after_safe == 0 &&
             (o->expect_safe ? (off ? (m->offs >= 2 && m->damps == 0) : (m->damps > 0 && m->offs == 1))
                             : (m->damps == 0 && m->offs == 1 && m->cmds == dm[0].cmds));
    if (!ok) {
      snprintf(why, sizeof why, "%s: motor %d (id %u, expected %s): %ld frames, FE first %d, FC second %d, "
               "FD last %d, %ld commands, %ld mismatches, %ld zero-torque, %ld damping, %ld FD, "
               "%ld commands after the safe state", o->name, i, o->cfg.motor[i].id,
               o->expect_safe ? (off ? "off" : "damped") : "commands", m->frames, m->first_zero,
               m->second_enter, m->last_special == MITCAN_SPECIAL_EXIT, m->cmds, m->mismatches,
               m->zeros, m->damps, m->offs, m->cmd_after_safe);
      return result(name, 0, why);
    }
  }
  long damped = 0, offs = 0;
  for (int i = 0; i < o->cfg.n_motors; ++i) {
    if (expected_off(o, i)) offs += dm[i].offs; else damped += dm[i].damps;
  }
  char tail[160] = "";
  if (o->expect_safe)
    snprintf(tail, sizeof tail, ", then the safe state only: %d motor(s) off (%ld FD frames), the "
             "other %d damped (%ld kp=0 kd=%.1f frames)", o->n_off, offs, o->cfg.n_motors - o->n_off,
             damped, o->cfg.damp_kd);
  snprintf(why, sizeof why, "%s: %d motors, FE (zero) then FC (enable) first, FD last, %ld command frames each decode to "
           "the commanded pattern within half an LSB%s", o->name, o->cfg.n_motors, dm[0].cmds, tail);
  return result(name, 1, why);
}

static int check_dump(const opts *o) {
  FILE *f = fopen(o->dump, "r");
  if (!f) return result("candump", 0, "cannot open the candump log");
  static dump_motor dm[RTC_CAN_MAX_MOTORS];
  char line[256], ifname[32];
  long lines = 0;
  while (fgets(line, sizeof line, f)) {
    unsigned id;
    uint8_t data[8];
    int len, i;
    if (parse_dump_line(line, ifname, &id, data, &len) || (i = motor_of(&o->cfg, ifname, id)) < 0) continue;
    ++lines;
    dump_frame(&o->cfg, &dm[i], i, data, len);
  }
  fclose(f);
  printf("VMTEST INFO candump %s: %ld command frames read\n", o->name, lines);
  return judge_dump(o, dm);
}

/* sched fifo:PRIO|idle -- PROGRAM ARGS: exec PROGRAM under that policy;
 * sched POLICY --pid PID: set it for a running task. */
static int sched_exec(int argc, char **argv) {
  if (argc < 5 || (strcmp(argv[3], "--") && strcmp(argv[3], "--pid"))) return 2;
  struct sched_param sp = {0};
  int pol = SCHED_IDLE;
  if (!strncmp(argv[2], "fifo:", 5)) { pol = SCHED_FIFO; sp.sched_priority = atoi(argv[2] + 5); }
  else if (strcmp(argv[2], "idle")) return 2;
  const pid_t pid = strcmp(argv[3], "--pid") ? 0 : (pid_t)atoi(argv[4]);
  if (sched_setscheduler(pid, pol, &sp)) { perror("can_vmtest sched"); return 1; }
  if (pid) return 0;
  execv(argv[4], &argv[4]);
  perror("can_vmtest sched: execv");
  return 127;
}

int main(int argc, char **argv) {
  static opts o;
  if (argc > 1 && !strcmp(argv[1], "sched")) return sched_exec(argc, argv);
  rtc_can_cfg_default(&o.cfg);
  o.seconds = 1.0;
  o.inject_at = 0.5;
  o.silent_id = -1;
  if (parse(&o, argc, argv)) {
    fprintf(stderr, "usage: can_vmtest run|check-dump CASE [FILE] --bus IF:ID,ID ... (see source)\n");
    return 2;
  }
  if (!strcmp(o.mode, "run")) return run(&o);
  if (!strcmp(o.mode, "check-dump")) return check_dump(&o);
  fprintf(stderr, "can_vmtest: unknown mode '%s'\n", o.mode);
  return 2;
}
