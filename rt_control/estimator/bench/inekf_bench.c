/* Per-tick cost of rtc_inekf_step: wall-time percentiles over many ticks of a
 * walking-like input (alternating feet with double support, so touchdowns,
 * lift-offs, 1- and 2-foot updates all occur).
 *   rtc_inekf_bench [--ticks N] [--warmup N] [--config all|walk|walk-nobias|double] [--quiet]
 * Under callgrind (instruction count per tick) see bench/callgrind_per_tick.sh. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rtc_inekf.h"

#define MAX_TICKS 2000000

static double g_ns[MAX_TICKS];

static double now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Tick k's input: a gentle sway, feet alternating every 400 ticks with 50 of
 * double support (or always both feet). */
static void make_input(long k, int both, rtc_inekf_imu *imu, int c[2], double fk[2][3],
                       double cov[2][3][3]) {
  const double t = (double)k * 1e-3;
  imu->gyro[0] = 0.2 * sin(5.0 * t);
  imu->gyro[1] = 0.3 * sin(7.0 * t + 1.0);
  imu->gyro[2] = 0.1 * sin(1.5 * t);
  imu->accel[0] = 1.5 * sin(15.7 * t);
  imu->accel[1] = 0.5 * sin(7.8 * t);
  imu->accel[2] = 9.81 + 0.5 * cos(15.7 * t);
  const long ph = k % 800;
  c[0] = both || !(ph >= 450 && ph < 750);
  c[1] = both || !(ph >= 50 && ph < 350);
  memset(cov, 0, sizeof(double) * 18);
  for (int i = 0; i < 2; ++i) {
    fk[i][0] = 0.1 * sin(15.7 * t + i);
    fk[i][1] = i ? -0.1 : 0.1;
    fk[i][2] = -0.8 + 0.02 * cos(15.7 * t);
    for (int a = 0; a < 3; ++a) cov[i][a][a] = 4e-6;
  }
}

/* Times `ticks` steps of one configuration after `warmup` untimed ones.
 * Returns 0, or 1 if the filter produced a non-finite estimate. */
static int run_config(int bias, int both, long ticks, long warmup, int quiet) {
  static rtc_inekf f;
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  prm.estimate_bias = bias;
  if (rtc_inekf_init(&f, &prm) != 0) return 1;
  rtc_inekf_imu imu;
  int c[2];
  double fk[2][3], cov[2][3][3];
  for (long k = 0; k < warmup; ++k) { /* caches, branch predictors */
    make_input(k, both, &imu, c, fk, cov);
    rtc_inekf_step(&f, &imu, c, fk, cov, 1e-3);
  }
  double overhead = 1e30;
  for (int i = 0; i < 1000; ++i) {
    const double a = now_ns(), b = now_ns();
    if (b - a < overhead) overhead = b - a;
  }
  for (long k = 0; k < ticks; ++k) {
    make_input(warmup + k, both, &imu, c, fk, cov);
    const double a = now_ns();
    rtc_inekf_step(&f, &imu, c, fk, cov, 1e-3);
    g_ns[k] = now_ns() - a;
  }
  qsort(g_ns, (size_t)ticks, sizeof(double), cmp_double);
  if (!quiet)
    printf("rtc_inekf_step [%-22s] %ld ticks: p50 %5.0f ns  p90 %5.0f ns  p99 %5.0f ns  "
           "p99.9 %6.0f ns  max %8.0f ns  (timer %2.0f ns incl.)\n",
           bias ? (both ? "bias, 2 feet always" : "bias, walking") :
                  (both ? "no bias, 2 feet always" : "no bias, walking"),
           ticks, g_ns[ticks / 2], g_ns[ticks * 9 / 10], g_ns[ticks * 99 / 100],
           g_ns[ticks * 999 / 1000], g_ns[ticks - 1], overhead);
  return isfinite(f.v[0]) && isfinite(f.P[3][3]) ? 0 : 1;
}

static int usage(const char *msg) {
  fprintf(stderr, "rtc_inekf_bench: %s (usage: rtc_inekf_bench [--ticks N] [--warmup N] "
                  "[--config all|walk|walk-nobias|double] [--quiet])\n", msg);
  return 2;
}

int main(int argc, char **argv) {
  long ticks = 200000, warmup = 2000;
  const char *config = "all";
  int quiet = 0;
  for (int i = 1; i < argc; ++i) {
    char *end = NULL;
    if (!strcmp(argv[i], "--ticks") && i + 1 < argc) {
      ticks = strtol(argv[++i], &end, 10);
      if (*end) return usage("--ticks wants an integer");
    } else if (!strcmp(argv[i], "--warmup") && i + 1 < argc) {
      warmup = strtol(argv[++i], &end, 10);
      if (*end || warmup < 0) return usage("--warmup wants a non-negative integer");
    } else if (!strcmp(argv[i], "--config") && i + 1 < argc) {
      config = argv[++i];
    } else if (!strcmp(argv[i], "--quiet")) {
      quiet = 1;
    } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      puts("usage: rtc_inekf_bench [--ticks N] [--warmup N] [--config all|walk|walk-nobias|double] [--quiet]");
      return 0;
    } else {
      return usage("unknown argument");
    }
  }
  if (ticks < 100 || ticks > MAX_TICKS) return usage("--ticks must be in [100, 2000000]");
  const int all = !strcmp(config, "all");
  if (!all && strcmp(config, "walk") && strcmp(config, "walk-nobias") && strcmp(config, "double"))
    return usage("unknown --config");
  int bad = 0;
  if (all || !strcmp(config, "walk")) bad |= run_config(1, 0, ticks, warmup, quiet);
  if (all || !strcmp(config, "walk-nobias")) bad |= run_config(0, 0, ticks, warmup, quiet);
  if (all || !strcmp(config, "double")) bad |= run_config(1, 1, ticks, warmup, quiet);
  if (bad) fprintf(stderr, "rtc_inekf_bench: non-finite estimate\n");
  return bad;
}
