/* rtc_gait_pick: which gaits of the compiled-in library the controller's Gait Generation
 * block mixes at a speed and slope, and with which weights: rtc_gait_select itself, so the
 * scenario tools never re-implement the selection.
 *
 * usage: rtc_gait_pick V_MPS SLOPE_RAD
 * Prints one JSON object: {"status", "n", "names", "idx", "w", "slope_weight", "slope_tan"}.
 * Exit: 0 ok, 2 bad arguments, 3 write failure. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rtc/rtc.h"
#include "rtc_gaitlib.h"

static int parse(const char *s, double lo, double hi, double *out) {
  char *end = NULL;
  errno = 0;
  const double v = strtod(s, &end);
  if (errno || end == s || *end || !isfinite(v) || v < lo || v > hi) return -1;
  *out = v;
  return 0;
}

int main(int argc, char **argv) {
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    puts("usage: rtc_gait_pick V_MPS SLOPE_RAD\n"
         "Prints the gaits rtc_gait_select mixes at speed V (m/s) on slope SLOPE (rad), as JSON.\n"
         "Exit: 0 ok, 2 bad arguments, 3 write failure.");
    return 0;
  }
  double v, slope;
  if (argc != 3 || parse(argv[1], -5, 5, &v) || parse(argv[2], -1, 1, &slope)) {
    fprintf(stderr, "rtc_gait_pick: expected V_MPS in [-5, 5] and SLOPE_RAD in [-1, 1] (see --help)\n");
    return 2;
  }
  rtc_gait_pick pick;
  const int status = rtc_gait_select(rtc_gaitlib_default()->gaits, rtc_gaitlib_default()->count, v, slope, &pick);
  printf("{\"status\": %d, \"n\": %d, \"names\": [", status, pick.n);
  for (int k = 0; k < pick.n; ++k)
    printf("%s\"%s\"", k ? ", " : "", rtc_gait_provenance_at(pick.idx[k])->name);
  printf("], \"idx\": [");
  for (int k = 0; k < pick.n; ++k) printf("%s%d", k ? ", " : "", pick.idx[k]);
  printf("], \"w\": [");
  for (int k = 0; k < pick.n; ++k) printf("%s%.17g", k ? ", " : "", pick.w[k]);
  printf("], \"slope_weight\": %.17g, \"slope_tan\": %.17g}\n", pick.slope_weight, pick.slope_tan);
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "rtc_gait_pick: write to stdout failed\n");
    return 3;
  }
  return 0;
}
