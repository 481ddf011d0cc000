/* Deterministic task input (see rtcd_profile.h). */
#include "rtcd_profile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rtcd_profile_init(rtcd_profile *p) {
  memset(p, 0, sizeof *p);
  p->walk_at_s = -1.0;
}

/* Parses one line into (t, v). Returns 1 for a point, 0 for blank/comment, -1 if bad. */
static int parse_line(char *line, double *t, double *v) {
  char *hash = strchr(line, '#');
  if (hash) *hash = '\0';
  for (char *c = line; *c; ++c)
    if (*c == ',') *c = ' ';
  char *s = line, *end;
  while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') ++s;
  if (!*s) return 0;
  *t = strtod(s, &end);
  if (end == s) return -1;
  s = end;
  *v = strtod(s, &end);
  if (end == s) return -1;
  while (*end == ' ' || *end == '\t' || *end == '\r' || *end == '\n') ++end;
  if (*end || !isfinite(*t) || !isfinite(*v)) return -1;
  return 1;
}

int rtcd_profile_load(rtcd_profile *p, const char *path, char *err, int errlen) {
  const double walk_at = p->walk_at_s;
  rtcd_profile_init(p);
  p->walk_at_s = walk_at;
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, (size_t)errlen, "profile '%s': cannot open", path);
    return -1;
  }
  char line[256];
  int lineno = 0, rc = 0;
  while (rc == 0 && fgets(line, sizeof line, f)) {
    double t, v;
    ++lineno;
    int r = parse_line(line, &t, &v);
    if (r < 0) {
      snprintf(err, (size_t)errlen, "profile '%s' line %d: expected 't_s v_mps'", path, lineno);
      rc = -1;
    } else if (r > 0 && !(t >= 0 && t <= 1e6 && fabs(v) <= RTCD_PROFILE_MAX_V)) {
      snprintf(err, (size_t)errlen, "profile '%s' line %d: t_s in [0, 1e6], |v_mps| <= %g",
               path, lineno, RTCD_PROFILE_MAX_V);
      rc = -1;
    } else if (r > 0 && p->n >= RTCD_PROFILE_MAX) {
      snprintf(err, (size_t)errlen, "profile '%s': more than %d points", path, RTCD_PROFILE_MAX);
      rc = -1;
    } else if (r > 0 && p->n > 0 && t <= p->t_s[p->n - 1]) {
      snprintf(err, (size_t)errlen, "profile '%s' line %d: times must increase", path, lineno);
      rc = -1;
    } else if (r > 0) {
      p->t_s[p->n] = t;
      p->v_mps[p->n] = v;
      p->n++;
    }
  }
  fclose(f);
  if (rc == 0 && p->n == 0) {
    snprintf(err, (size_t)errlen, "profile '%s': no points", path);
    rc = -1;
  }
  if (rc != 0) p->n = 0;
  return rc;
}

double rtcd_profile_eval(const rtcd_profile *p, double t_s) {
  if (t_s <= p->t_s[0]) return p->v_mps[0];
  for (int i = 1; i < p->n; ++i) {
    if (t_s <= p->t_s[i]) {
      const double a = (t_s - p->t_s[i - 1]) / (p->t_s[i] - p->t_s[i - 1]);
      return p->v_mps[i - 1] + a * (p->v_mps[i] - p->v_mps[i - 1]);
    }
  }
  return p->v_mps[p->n - 1];
}

void rtcd_profile_apply(const rtcd_profile *p, double t_s, rtc_request *req) {
  if (p->walk_at_s >= 0 && t_s >= p->walk_at_s && req->mode == RTC_MODE_STAND)
    req->mode = RTC_MODE_WALK;
  if (req->mode == RTC_MODE_WALK && p->n > 0) req->v_target = rtcd_profile_eval(p, t_s);
}
