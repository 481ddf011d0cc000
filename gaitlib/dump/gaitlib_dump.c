/* gaitlib_dump: prints the committed gait library (gaitlib/include/cosmos_gaitlib.h,
 * the header the controller is compiled with) as JSON on stdout, so the scenario analysis
 * compares the simulation with exactly the gait the controller looks up (Fig. 13-15).
 * With --data FILE it prints a sweep's data file (gaits.jsonl, offline_opt/sweep/README.md:
 * one gait per line with the same fields) in the same document shape, so the same tools
 * read a library too large for a header.
 *
 * usage: gaitlib_dump [--data GAITS.jsonl]
 * Exit: 0 ok, 2 usage, 3 write failure, 4 a data file that cannot be read or parsed. */
#define _POSIX_C_SOURCE 200809L /* getline: a data line is ~40 kB */
#include <stdio.h>
#include <stdlib.h>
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

static void gait(const char *name, const char *status, const rtc_gait *g) {
  printf("  {\"name\": \"%s\", \"status\": \"%s\", \"target_speed\": %.17g, "
         "\"achieved_speed\": %.17g, \"slope\": %.17g, \"step_time\": %.17g,\n   ",
         name, status, g->target_speed, g->achieved_speed, g->slope, g->step_time);
  series("com_x", g->com_x, RTC_GAIT_NPHASE, ", ");
  series("com_z", g->com_z, RTC_GAIT_NPHASE, ",\n   ");
  series("body_x", g->body_x, RTC_GAIT_NPHASE, ", ");
  series("body_z", g->body_z, RTC_GAIT_NPHASE, ",\n   ");
  matrix("q", g->q, ",\n   ");
  matrix("qd", g->qd, ",\n   ");
  matrix("tau", g->tau, "}");
}

/* ---- gaits.jsonl: a small JSON reader for the fields gait() prints; anything else on a
 * line (axes, provenance, the other rtc_gait fields) is parsed and skipped. ---- */

typedef struct {
  const char *p;
  int ok;
} reader;

static void ws(reader *r) {
  while (*r->p == ' ' || *r->p == '\t' || *r->p == '\n' || *r->p == '\r') ++r->p;
}

static int expect(reader *r, char c) {
  ws(r);
  if (*r->p != c) return r->ok = 0;
  ++r->p;
  return 1;
}

/* A string into out (cap bytes, NUL-terminated); escapes other than \" \\ \/ refused
 * (gait names and Ipopt statuses are plain). out may be NULL: skipped. */
static void string(reader *r, char *out, size_t cap) {
  size_t n = 0;
  if (!expect(r, '"')) return;
  while (*r->p && *r->p != '"') {
    char c = *r->p++;
    if (c == '\\') {
      c = *r->p++;
      if (c != '"' && c != '\\' && c != '/') { r->ok = 0; return; }
    }
    if (out) {
      if (n + 1 >= cap) { r->ok = 0; return; }
      out[n++] = c;
    }
  }
  if (out) out[n] = 0;
  if (!expect(r, '"')) return;
}

static double number(reader *r) {
  ws(r);
  char *end;
  const double v = strtod(r->p, &end);
  if (end == r->p) r->ok = 0;
  r->p = end;
  return v;
}

static void skip_value(reader *r, int depth) {
  ws(r);
  if (depth > 32) { r->ok = 0; return; }
  const char c = *r->p;
  if (c == '"') {
    string(r, NULL, 0);
  } else if (c == '[' || c == '{') {
    const char close = c == '[' ? ']' : '}';
    ++r->p;
    ws(r);
    if (*r->p == close) { ++r->p; return; }
    while (r->ok) {
      if (close == '}') {
        string(r, NULL, 0);
        expect(r, ':');
      }
      skip_value(r, depth + 1);
      ws(r);
      if (*r->p == ',') { ++r->p; continue; }
      expect(r, close);
      return;
    }
  } else if (!strncmp(r->p, "true", 4) || !strncmp(r->p, "null", 4)) {
    r->p += 4;
  } else if (!strncmp(r->p, "false", 5)) {
    r->p += 5;
  } else {
    number(r);
  }
}

/* Exactly n numbers: [v0, ..., vn-1]. */
static void numbers(reader *r, double *v, int n) {
  expect(r, '[');
  for (int k = 0; k < n && r->ok; ++k) {
    if (k) expect(r, ',');
    v[k] = number(r);
  }
  expect(r, ']');
}

static void rows(reader *r, double m[RTC_GAIT_NPHASE][RTC_NJ]) {
  expect(r, '[');
  for (int k = 0; k < RTC_GAIT_NPHASE && r->ok; ++k) {
    if (k) expect(r, ',');
    numbers(r, m[k], RTC_NJ);
  }
  expect(r, ']');
}

/* One line's gait; returns the number of the printed fields it had (all 13 needed). */
static int parse_gait(reader *r, char *name, char *status, size_t cap, rtc_gait *g) {
  int seen = 0;
  char key[64];
  expect(r, '{');
  ws(r);
  if (*r->p == '}') return 0;
  while (r->ok) {
    string(r, key, sizeof key);
    expect(r, ':');
    if (!r->ok) break;
    int hit = 1;
    if (!strcmp(key, "name")) string(r, name, cap);
    else if (!strcmp(key, "status")) string(r, status, cap);
    else if (!strcmp(key, "target_speed")) g->target_speed = number(r);
    else if (!strcmp(key, "achieved_speed")) g->achieved_speed = number(r);
    else if (!strcmp(key, "slope")) g->slope = number(r);
    else if (!strcmp(key, "step_time")) g->step_time = number(r);
    else if (!strcmp(key, "com_x")) numbers(r, g->com_x, RTC_GAIT_NPHASE);
    else if (!strcmp(key, "com_z")) numbers(r, g->com_z, RTC_GAIT_NPHASE);
    else if (!strcmp(key, "body_x")) numbers(r, g->body_x, RTC_GAIT_NPHASE);
    else if (!strcmp(key, "body_z")) numbers(r, g->body_z, RTC_GAIT_NPHASE);
    else if (!strcmp(key, "q")) rows(r, g->q);
    else if (!strcmp(key, "qd")) rows(r, g->qd);
    else if (!strcmp(key, "tau")) rows(r, g->tau);
    else { skip_value(r, 0); hit = 0; }
    seen += hit;
    ws(r);
    if (*r->p == ',') { ++r->p; continue; }
    expect(r, '}');
    break;
  }
  ws(r);
  if (*r->p) r->ok = 0;  /* one object per line */
  return seen;
}

static int dump_data(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "gaitlib_dump: cannot open %s\n", path);
    return 4;
  }
  static rtc_gait g; /* ~13 kB: not on the stack */
  char name[256], status[256];
  char *line = NULL;
  size_t cap = 0;
  long lineno = 0;
  int count = 0, rc = 0;
  printf("{\"data_file\": \"");
  for (const char *c = path; *c; ++c) /* JSON-escaped: a path may hold anything */
    if (*c == '"' || *c == '\\') printf("\\%c", *c);
    else if ((unsigned char)*c < 0x20) printf("\\u%04x", (unsigned char)*c);
    else putchar(*c);
  printf("\", \"nphase\": %d, \"gaits\": [\n", RTC_GAIT_NPHASE);
  while (getline(&line, &cap, f) >= 0) {
    ++lineno;
    reader r = {line, 1};
    ws(&r);
    if (!*r.p) continue; /* blank line */
    memset(&g, 0, sizeof g);
    name[0] = status[0] = 0;
    const int seen = parse_gait(&r, name, status, sizeof name, &g);
    if (!r.ok || seen != 13) {
      fprintf(stderr, "gaitlib_dump: %s:%ld: not a gait line (%s)\n", path, lineno,
              r.ok ? "a field is missing" : "bad JSON or a field of the wrong size");
      rc = 4;
      break;
    }
    if (count++) printf(",\n");
    gait(name, status, &g);
  }
  if (!rc && ferror(f)) {
    fprintf(stderr, "gaitlib_dump: reading %s failed\n", path);
    rc = 4;
  }
  free(line);
  fclose(f);
  printf("\n]}\n");
  return rc;
}

int main(int argc, char **argv) {
  if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    puts("usage: gaitlib_dump [--data GAITS.jsonl]\n"
         "  prints the compiled-in gait library as JSON on stdout; with --data, a sweep's\n"
         "  gaits.jsonl (one gait per line) in the same shape");
    return 0;
  }
  int rc = 0;
  if (argc == 3 && !strcmp(argv[1], "--data")) {
    rc = dump_data(argv[2]);
  } else if (argc != 1) {
    fprintf(stderr, "gaitlib_dump: bad argument '%s' (see --help)\n", argv[1]);
    return 2;
  } else {
    printf("{\"generator\": \"%s\", \"created_utc\": \"%s\", \"nphase\": %d, \"gaits\": [\n",
           RTC_GAITLIB_GENERATOR, RTC_GAITLIB_CREATED_UTC, RTC_GAIT_NPHASE);
    for (int i = 0; i < RTC_GAIT_COUNT; ++i) {
      gait(rtc_gaitlib_provenance[i].name, rtc_gaitlib_provenance[i].status, &rtc_gaitlib_gaits[i]);
      printf("%s\n", i + 1 < RTC_GAIT_COUNT ? "," : "");
    }
    printf("]}\n");
  }
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "gaitlib_dump: write to stdout failed\n");
    return 3;
  }
  return rc;
}
