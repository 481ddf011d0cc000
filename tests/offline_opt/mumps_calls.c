/* LD_PRELOAD shim that counts MUMPS calls by job and their thread CPU time, printed at
 * exit: how many factorizations Ipopt's inertia correction asks for per iteration; and,
 * per factorization, MUMPS's own flop count, delayed pivots and factor size (what an
 * ordering buys). MUMPS_ICNTL="12=2,7=5" overrides ICNTL entries before the analysis,
 * for experiments with controls Ipopt 3.11 has no option for.
 *   LD_PRELOAD=build/tests/offline_opt/libmumps_calls.so build/tests/offline_opt/bench_hessian ...
 * (a measuring tool for docs/benchmarks.md, not part of the optimiser). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <dmumps_c.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

enum { kJobs = 8 }; /* MUMPS jobs -2 .. 5 */
static long calls[kJobs];
static double cpu_s[kJobs];
/* per factorization: flops done (RINFOG(3)), delayed pivots (INFOG(13)), factor entries
 * (INFOG(29)), summed for the averages printed at exit */
static double fact_flops, fact_delayed, fact_entries, fact_est_flops;
static int icntl_seen[40];

static double thread_cpu(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

void dmumps_c(DMUMPS_STRUC_C *id) {
  static void (*real)(DMUMPS_STRUC_C *);
  if (!real) *(void **)&real = dlsym(RTLD_NEXT, "dmumps_c");
  const int job = id->job;
  /* MUMPS_ICNTL="12=2,6=5": ICNTL overrides before the analysis (an experiment: Ipopt
   * 3.11 exposes only some of them as options). */
  const char *ov = getenv("MUMPS_ICNTL");
  if (ov && (job == 1 || job == 4 || job == 6)) {
    for (const char *c = ov; *c;) {
      char *e;
      const long k = strtol(c, &e, 10);
      if (*e != '=') break;
      const long v = strtol(e + 1, &e, 10);
      if (k >= 1 && k <= 60) id->icntl[k - 1] = (int)v;
      c = *e == ',' ? e + 1 : e;
    }
  }
  const double t0 = thread_cpu();
  real(id);
  if (job >= -2 && job <= 5) {
    calls[job + 2]++;
    cpu_s[job + 2] += thread_cpu() - t0;
  }
  if (job == 2) {
    fact_flops += id->rinfog[2];
    fact_est_flops += id->rinfog[0];
    fact_delayed += id->infog[12];
    fact_entries += id->infog[28] < 0 ? -1e6 * id->infog[28] : id->infog[28];
    for (int i = 0; i < 40; ++i) icntl_seen[i] = id->icntl[i];
  }
}

__attribute__((destructor)) static void report(void) {
  static const char *const names[kJobs] = {"end", "init", "", "analysis", "factorization",
                                           "solve", "", ""};
  for (int j = 0; j < kJobs; ++j)
    if (calls[j])
      fprintf(stderr, "mumps job %d (%s): %ld calls, %.3f s thread CPU\n", j - 2, names[j],
              calls[j], cpu_s[j]);
  const long nf = calls[2 + 2];
  if (nf) {
    fprintf(stderr,
            "mumps per factorization: %.1f MFlop done (%.1f estimated), %.0f delayed pivots, "
            "%.0f k factor entries, %.2f GFlop/s\n",
            1e-6 * fact_flops / nf, 1e-6 * fact_est_flops / nf, fact_delayed / nf,
            1e-3 * fact_entries / nf, 1e-9 * fact_flops / cpu_s[2 + 2]);
    fprintf(stderr, "mumps ICNTL(1..40) at the last factorization:");
    for (int i = 0; i < 40; ++i) fprintf(stderr, " %d", icntl_seen[i]);
    fprintf(stderr, "\n");
  }
}
