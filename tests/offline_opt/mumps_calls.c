/* LD_PRELOAD shim that counts MUMPS calls by job and their thread CPU time, printed at
 * exit: how many factorizations Ipopt's inertia correction asks for per iteration.
 *   LD_PRELOAD=build/tests/offline_opt/libmumps_calls.so build/tests/offline_opt/bench_hessian ...
 * (a measuring tool for docs/benchmarks.md, not part of the optimiser). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <dmumps_c.h>
#include <stdio.h>
#include <time.h>

enum { kJobs = 8 }; /* MUMPS jobs -2 .. 5 */
static long calls[kJobs];
static double cpu_s[kJobs];

static double thread_cpu(void) {
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

void dmumps_c(DMUMPS_STRUC_C *id) {
  static void (*real)(DMUMPS_STRUC_C *);
  if (!real) *(void **)&real = dlsym(RTLD_NEXT, "dmumps_c");
  const int job = id->job;
  const double t0 = thread_cpu();
  real(id);
  if (job >= -2 && job <= 5) {
    calls[job + 2]++;
    cpu_s[job + 2] += thread_cpu() - t0;
  }
}

__attribute__((destructor)) static void report(void) {
  static const char *const names[kJobs] = {"end", "init", "", "analysis", "factorization",
                                           "solve", "", ""};
  for (int j = 0; j < kJobs; ++j)
    if (calls[j])
      fprintf(stderr, "mumps job %d (%s): %ld calls, %.3f s thread CPU\n", j - 2, names[j],
              calls[j], cpu_s[j]);
}
