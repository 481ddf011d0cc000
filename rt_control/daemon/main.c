/* rt_control: the Cosmos controller daemon (rtc_core over LCM). Flags: --help. */
#define _GNU_SOURCE
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#include "rtcd.h"

static volatile sig_atomic_t g_stop = 0;
static volatile sig_atomic_t g_reset = 0;
static void on_signal(int sig) { (void)sig; g_stop = 1; }
static void on_reset(int sig) { (void)sig; g_reset = 1; }

/* A bad command line and a failed start share code 2: nothing ran. */
enum { EXIT_RUNTIME = 1, EXIT_USAGE = 2, EXIT_SETUP = 2 };

static const char *USAGE =
    "usage: rt_control [options]\n"
    "  --lockstep              tick once per received STATE (default: real time)\n"
    "  --realtime              fixed-rate loop on clock_nanosleep(TIMER_ABSTIME)\n"
    "  --rate HZ               real-time rate (default 1000)\n"
    "  --priority N            SCHED_FIFO priority 1..99 (default: none)\n"
    "  --cpu N                 pin to CPU N\n"
    "  --no-mlock              skip mlockall\n"
    "  --velocity-source=estimator|ground-truth|zero\n"
    "                          torso velocity input: the contact-aided InEKF (default), the\n"
    "                          simulator's GROUND_TRUTH (simulation only), or zero\n"
    "  --mode idle|stand|walk  request until the first REQUEST message (default idle)\n"
    "  --v-target V            forward speed of that request, m/s (default 0)\n"
    "  --profile FILE          walk mode: v_target follows FILE's 't_s v_mps' points\n"
    "                          (piecewise linear in the STATE's sim time, <= 64 points)\n"
    "  --walk-at S             stand -> walk at sim time S (deterministic, no REQUEST)\n"
    "  --stale-ms MS           sensor age that means damping (default 5)\n"
    "  --sensor-loss-exit-ms MS  real time: once a STATE has come, exit 5 after MS without\n"
    "                          one (the controller has damped after --stale-ms; must be\n"
    "                          longer); 0 = never (default 500)\n"
    "  --telemetry-every N     telemetry every N ticks (default 1)\n"
    "  --max-ticks N           exit after N ticks\n"
    "  --timeout-ms MS         lockstep: exit 3 if no STATE for MS (default 0: wait)\n"
    "  --motors lcm|can        motor backend: LCM CMD/STATE (the simulator, default) or\n"
    "                          MIT-mode CAN motors (joint q/qd/tau from their replies;\n"
    "                          IMU and ankle F/T still from STATE)\n"
    "  --can-if LIST           CAN interfaces, e.g. can0,can1,can2,can3: motor ids 1..10 =\n"
    "                          joints in CONVENTIONS order, spread evenly (<= 3 per bus)\n"
    "  --lcm-url URL           (default udpm://239.255.76.67:7667?ttl=0)\n"
    "  --prefix P              channel prefix (default COSMOS_, <= 32 characters)\n"
    "  --lcm-any-source        no source filter on the LCM sockets (only on a host that is\n"
    "                          isolated itself)\n"
    "Reset: a latched e-stop or fault is cleared only by SIGUSR1 to this process (a local\n"
    "act; REQUEST MODE_RESET over LCM is dropped). After it the controller idles until a\n"
    "new REQUEST.\n"
    "exit codes:\n"
    "  0  stopped (signal, --max-ticks) with no latched fault\n"
    "  1  a runtime (LCM) error\n"
    "  2  bad option or value (one line on stderr), or start-up failed (mlockall,\n"
    "     SCHED_FIFO, LCM, CAN sockets)\n"
    "  3  lockstep: no STATE for --timeout-ms\n"
    "  4  stopped with a latched fault: controller (faults 0x.. in the summary) or CAN\n"
    "     (CAN motors: faults 0x..); faults clear only by SIGUSR1 (Reset above)\n"
    "  5  real time: sensors lost for --sensor-loss-exit-ms (after damping)\n";

typedef struct {
  rtcd_config c;
  int priority, cpu, mlock, timeout_ms, sensor_loss_ms;
  long long max_ticks;
  const char *profile_path;
  double walk_at_s;
  const char *can_if;
} options;

static int parse_mode(const char *s) {
  if (!strcmp(s, "idle")) return RTC_MODE_IDLE;
  if (!strcmp(s, "stand")) return RTC_MODE_STAND;
  if (!strcmp(s, "walk")) return RTC_MODE_WALK;
  return -1;
}

static int parse_long(const char *s, long long lo, long long hi, long long *out) {
  char *end;
  long long v = strtoll(s, &end, 10);
  if (!*s || *end || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

static int parse_double(const char *s, double lo, double hi, double *out) {
  char *end;
  double v = strtod(s, &end);
  if (!*s || *end || !(v >= lo && v <= hi)) return 0;
  *out = v;
  return 1;
}

static int parse_seconds(const char *s, double *out) {
  char *end;
  double v = strtod(s, &end);
  if (!*s || *end || !(v >= 0 && v < 1e6)) return -1;
  *out = v;
  return 0;
}

/* Returns 0, 1 for --help, -1 on a bad option (message printed). */
static int parse(int argc, char **argv, options *o) {
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    long long n;
    if (!strcmp(a, "--help")) return 1;
    else if (!strcmp(a, "--lockstep")) o->c.lockstep = 1;
    else if (!strcmp(a, "--realtime")) o->c.lockstep = 0;
    else if (!strcmp(a, "--no-mlock")) o->mlock = 0;
    else if (!strcmp(a, "--velocity-source=ground-truth")) o->c.velocity_source = RTCD_VEL_GROUND_TRUTH;
    else if (!strcmp(a, "--velocity-source=zero")) o->c.velocity_source = RTCD_VEL_ZERO;
    else if (!strcmp(a, "--velocity-source=estimator")) o->c.velocity_source = RTCD_VEL_ESTIMATOR;
    else if (v && !strcmp(a, "--rate") && !parse_long(v, 1, 10000, &n)) o->c.period_ns = 1000000000LL / n, ++i;
    else if (v && !strcmp(a, "--priority") && !parse_long(v, 1, 99, &n)) o->priority = (int)n, ++i;
    else if (v && !strcmp(a, "--cpu") && !parse_long(v, 0, 1023, &n)) o->cpu = (int)n, ++i;
    else if (v && !strcmp(a, "--stale-ms") && !parse_long(v, 1, 10000, &n)) o->c.stale_us = n * 1000, ++i;
    else if (v && !strcmp(a, "--sensor-loss-exit-ms") && !parse_long(v, 0, 1 << 30, &n))
      o->sensor_loss_ms = (int)n, ++i;
    else if (v && !strcmp(a, "--telemetry-every") && !parse_long(v, 0, 1000000, &n)) o->c.telemetry_every = (int)n, ++i;
    else if (v && !strcmp(a, "--max-ticks") && !parse_long(v, 1, 1LL << 50, &n)) o->max_ticks = n, ++i;
    else if (v && !strcmp(a, "--timeout-ms") && !parse_long(v, 0, 1 << 30, &n)) o->timeout_ms = (int)n, ++i;
    else if (v && !strcmp(a, "--mode") && parse_mode(v) >= 0) o->c.initial_mode = parse_mode(v), ++i;
    else if (v && !strcmp(a, "--v-target") && parse_double(v, -2.0, 2.0, &o->c.initial_v)) ++i;
    else if (v && !strcmp(a, "--profile")) o->profile_path = v, ++i;
    else if (v && !strcmp(a, "--walk-at") && parse_seconds(v, &o->walk_at_s) == 0) ++i;
    else if (v && !strcmp(a, "--motors") && rtcd_motors_parse_backend(v) >= 0)
      o->c.motor_backend = rtcd_motors_parse_backend(v), ++i;
    else if (v && !strcmp(a, "--can-if")) o->can_if = v, ++i;
    else if (v && !strcmp(a, "--lcm-url")) o->c.lcm_url = v, ++i;
    else if (!strcmp(a, "--lcm-any-source")) o->c.lcm_any_source = 1;
    else if (v && !strcmp(a, "--prefix") && strlen(v) <= 32) o->c.prefix = v, ++i;
    else {
      fprintf(stderr, "rt_control: bad option '%s' (see --help)\n", a);
      return -1;
    }
  }
  return 0;
}

/* Real-time setup; each failure is reported and fatal (asked for explicitly). */
static int setup_realtime(const options *o) {
  if (o->mlock && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    perror("rt_control: mlockall");
    return -1;
  }
  if (o->cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o->cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      perror("rt_control: sched_setaffinity");
      return -1;
    }
  }
  if (o->priority > 0) {
    struct sched_param sp = {.sched_priority = o->priority};
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      perror("rt_control: sched_setscheduler(SCHED_FIFO)");
      return -1;
    }
  }
  return 0;
}

static void summary(const rtcd *d, int rc) {
  fprintf(stderr,
          "rt_control: exit %d: ticks %lld, deadline misses %lld, rx state %lld (repeats %lld), "
          "request %lld, ground truth %lld, dropped %lld, faults 0x%x, mode %d\n",
          rc, (long long)d->ticks, (long long)d->deadline_misses, (long long)d->rx_state,
          (long long)d->rx_repeats, (long long)d->rx_req, (long long)d->rx_gt,
          (long long)d->rx_dropped, d->ctl.faults | d->daemon_faults, d->ctl.mode);
  fprintf(stderr,
          "rt_control: rejected: state nonfinite %lld implausible %lld old %lld jump %lld "
          "conflict %lld; request reset %lld other %lld; local resets %lld\n",
          (long long)d->rej_state[RTCD_RX_NONFINITE], (long long)d->rej_state[RTCD_RX_IMPLAUSIBLE],
          (long long)d->rej_state[RTCD_RX_OLD], (long long)d->rej_state[RTCD_RX_JUMP],
          (long long)d->rej_state[RTCD_RX_CONFLICT], (long long)d->rej_req[RTCD_RX_RESET],
          (long long)(d->rej_req[RTCD_RX_NONFINITE] + d->rej_req[RTCD_RX_IMPLAUSIBLE] +
                      d->rej_req[RTCD_RX_OLD]),
          (long long)d->local_resets);
  if (d->cfg.lockstep)
    fprintf(stderr, "rt_control: lockstep commands resent for repeated states %lld\n",
            (long long)d->cmd_resends);
  fprintf(stderr, "rt_control: steps taken (stance switches in walk mode) %lld\n",
          (long long)d->stance_switches);
  fprintf(stderr, "rt_control: compute p50 %lld us p99 %lld us max %.1f us (bin upper edges)\n",
          (long long)rtcd_hist_percentile(&d->compute, 0.5) / 1000,
          (long long)rtcd_hist_percentile(&d->compute, 0.99) / 1000, d->compute.max_ns / 1e3);
  if (d->mot.backend == RTCD_MOTORS_CAN) {
    fprintf(stderr, "rt_control: CAN motors: faults 0x%x, zero-torque ticks %lld, outstanding %llu\n",
            d->mot.faults, (long long)d->mot.zero_ticks,
            (unsigned long long)rtc_can_outstanding(&d->mot.drv));
    for (int b = 0; b < d->mot.drv.cfg.n_buses; ++b)
      fprintf(stderr, "rt_control: %s: tx %llu rx %llu replies %llu err frames %llu drops %u\n",
              d->mot.drv.cfg.bus[b].ifname, (unsigned long long)d->mot.drv.bus[b].st.tx,
              (unsigned long long)d->mot.drv.bus[b].st.rx,
              (unsigned long long)d->mot.drv.bus[b].st.rx_reply,
              (unsigned long long)d->mot.drv.bus[b].st.err_frames, d->mot.drv.bus[b].st.kernel_drops);
  }
  if (!d->cfg.lockstep)
    fprintf(stderr, "rt_control: tick grid moved %+.3f ms in all to follow STATE's clock\n",
            d->phase_shift_ns / 1e6);
  if (d->latency.n)
    fprintf(stderr, "rt_control: wake-up latency p50 %lld us p99 %lld us max %.1f us\n",
            (long long)rtcd_hist_percentile(&d->latency, 0.5) / 1000,
            (long long)rtcd_hist_percentile(&d->latency, 0.99) / 1000, d->latency.max_ns / 1e3);
}

int main(int argc, char **argv) {
  options o = {{"udpm://239.255.76.67:7667?ttl=0", "COSMOS_", 0, 1000000, RTCD_VEL_ESTIMATOR, 1, 5000,
                RTC_MODE_IDLE, 0.0, NULL, RTCD_MOTORS_LCM, NULL, NULL, NULL, 0, NULL},
               0, -1, 1, 0, 500, 0, NULL, -1.0, NULL};
  int p = parse(argc, argv, &o);
  if (p > 0) fputs(USAGE, stdout);
  if (p) return p > 0 ? 0 : EXIT_USAGE;
  if (o.sensor_loss_ms > 0 && (int64_t)o.sensor_loss_ms * 1000 <= o.c.stale_us) {
    fprintf(stderr, "rt_control: --sensor-loss-exit-ms %d must be longer than --stale-ms %lld "
            "(damp first), or 0\n", o.sensor_loss_ms, (long long)(o.c.stale_us / 1000));
    return EXIT_USAGE;
  }
  if (!o.c.lockstep) o.c.sensor_loss_exit_us = (int64_t)o.sensor_loss_ms * 1000;
  if (o.c.velocity_source == RTCD_VEL_ZERO)
    fprintf(stderr, "rt_control: velocity input is ZERO: standing only\n");
  else if (o.c.velocity_source == RTCD_VEL_GROUND_TRUTH)
    fprintf(stderr, "rt_control: velocity input is the simulator's GROUND TRUTH (not for hardware)\n");
  static rtcd d;
  static rtcd_profile profile;
  char err[256];
  rtcd_profile_init(&profile);
  profile.walk_at_s = o.walk_at_s;
  if (o.profile_path && rtcd_profile_load(&profile, o.profile_path, err, sizeof err) != 0) {
    fprintf(stderr, "rt_control: %s\n", err);
    return EXIT_USAGE;
  }
  if (o.profile_path || o.walk_at_s >= 0) o.c.profile = &profile;
  static rtc_can_cfg can_cfg;
  if (o.c.motor_backend == RTCD_MOTORS_CAN) {
    if (!o.can_if) {
      fprintf(stderr, "rt_control: --motors can needs --can-if LIST\n");
      return EXIT_USAGE;
    }
    if (rtcd_motors_table(o.can_if, 1e9 / (double)o.c.period_ns, &can_cfg, err, sizeof err) != 0) {
      fprintf(stderr, "rt_control: %s\n", err);
      return EXIT_USAGE;
    }
    o.c.can = &can_cfg;
  } else if (o.can_if) {
    fprintf(stderr, "rt_control: --can-if needs --motors can\n");
    return EXIT_USAGE;
  }
  /* Before init: LCM's receive thread, created in rtcd_init, inherits SCHED_FIFO and the
   * CPU set (set afterwards, only the main thread had them, and STATE reached it up to
   * 95 ms late under load), and init's memory is locked as well. */
  if (!o.c.lockstep && setup_realtime(&o) != 0) return EXIT_SETUP;
  o.c.local_reset = &g_reset;
  if (rtcd_init(&d, &o.c, err, sizeof err) != 0) {
    fprintf(stderr, "rt_control: %s\n", err);
    return EXIT_SETUP;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sa.sa_handler = on_reset;
  sigaction(SIGUSR1, &sa, NULL);
  int rc = o.c.lockstep ? rtcd_run_lockstep(&d, &g_stop, o.max_ticks, o.timeout_ms)
                        : rtcd_run_realtime(&d, &g_stop, o.max_ticks);
  rtcd_send_damping(&d, 10);
  const uint32_t ctl_faults = d.ctl.faults, can_faults = d.mot.faults;
  const int code = rc == RTCD_RUN_TIMEOUT       ? 3
                   : rc == RTCD_RUN_SENSOR_LOSS ? 5
                   : rc != 0                    ? EXIT_RUNTIME
                   : (ctl_faults || can_faults) ? 4
                                                : 0;
  summary(&d, code);
  rtcd_destroy(&d);
  if (rc == RTCD_RUN_TIMEOUT)
    fprintf(stderr, "rt_control: lockstep timeout: no STATE for %d ms\n", o.timeout_ms);
  if (rc == RTCD_RUN_SENSOR_LOSS)
    fprintf(stderr, "rt_control: sensors lost: no STATE for %d ms (damped after %lld ms)\n",
            o.sensor_loss_ms, (long long)(o.c.stale_us / 1000));
  if (code == 4)
    fprintf(stderr, "rt_control: ended with a latched fault: controller 0x%x, CAN 0x%x\n",
            ctl_faults, can_faults);
  return code;
}
