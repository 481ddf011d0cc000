/* gaitlib_dump: prints the committed gait library (gaitlib/include/cosmos_gaitlib.h,
 * the header the controller is compiled with) as JSON on stdout, so the scenario analysis
 * compares the simulation with exactly the gait the controller looks up (Fig. 13-15).
 *
 * usage: gaitlib_dump          Exit: 0 ok, 2 usage, 3 write failure. */
#include <stdio.h>
#include <string.h>

#include "cosmos_gaitlib.h"

static void series(const char *name, const double *v, int n, const char *sep) {
  printf("\"%s\": [", name);
  for (int k = 0; k < n; ++k) printf("%s%.17g", k ? ", " : "", v[k]);
  printf("]%s", sep);
}

static void matrix(const char *name, const double m[RTC_GAIT_NPHASE][RTC_NJ], const char *sep) {
  printf("\"%s\": [", name);
  for (int k = 0; k < RTC_GAIT_NPHASE; ++k) {
    printf("%s[", k ? ", " : "");
    for (int j = 0; j < RTC_NJ; ++j) printf("%s%.17g", j ? ", " : "", m[k][j]);
    printf("]");
  }
  printf("]%s", sep);
}

static void gait(int i) {
  const rtc_gait *g = &rtc_gaitlib_gaits[i];
  const rtc_gait_provenance *p = &rtc_gaitlib_provenance[i];
  printf("  {\"name\": \"%s\", \"status\": \"%s\", \"target_speed\": %.17g, "
         "\"achieved_speed\": %.17g, \"slope\": %.17g, \"step_time\": %.17g,\n   ",
         p->name, p->status, g->target_speed, g->achieved_speed, g->slope, g->step_time);
  series("com_x", g->com_x, RTC_GAIT_NPHASE, ", ");
  series("com_z", g->com_z, RTC_GAIT_NPHASE, ",\n   ");
  series("body_x", g->body_x, RTC_GAIT_NPHASE, ", ");
  series("body_z", g->body_z, RTC_GAIT_NPHASE, ",\n   ");
  matrix("q", g->q, ",\n   ");
  matrix("qd", g->qd, ",\n   ");
  matrix("tau", g->tau, "}");
}

int main(int argc, char **argv) {
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    puts("usage: gaitlib_dump   (prints the compiled-in gait library as JSON on stdout)");
    return 0;
  }
  if (argc != 1) {
    fprintf(stderr, "gaitlib_dump: bad argument '%s': takes none (see --help)\n", argv[1]);
    return 2;
  }
  printf("{\"generator\": \"%s\", \"created_utc\": \"%s\", \"nphase\": %d, \"gaits\": [\n",
         RTC_GAITLIB_GENERATOR, RTC_GAITLIB_CREATED_UTC, RTC_GAIT_NPHASE);
  for (int i = 0; i < RTC_GAIT_COUNT; ++i) {
    gait(i);
    printf("%s\n", i + 1 < RTC_GAIT_COUNT ? "," : "");
  }
  printf("]}\n");
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "gaitlib_dump: write to stdout failed\n");
    return 3;
  }
  return 0;
}
