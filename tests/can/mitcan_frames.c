/* Frames produced by the C codec for the DBC check (test_mitcan_dbc.py), with the
 * codec's own decode of each: one line per frame,
 *   cmd   CANID HEX8  p v kp kd t        (mitcan_pack_cmd, then mitcan_unpack_cmd)
 *   reply CANID HEX6  id p v t           (mitcan_pack_reply, then mitcan_parse_reply)
 * for the MITCAN_COSMOS range table: random values (some out of range, so clamped),
 * the zero-torque command and the all-maxima command (stepped off the special frame).
 * usage: mitcan_frames [N]    Exit: 0 ok, 1 codec error, 2 usage. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mitcan.h"

static unsigned long long rng = 88172645463325252ull;
static double uni(double lo, double hi) { /* xorshift64 */
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return lo + (hi - lo) * (double)(rng >> 11) / 9007199254740992.0;
}

static int cmd_line(const mitcan_range *r, int id, const mitcan_cmd *c) {
  uint8_t f[MITCAN_CMD_LEN];
  mitcan_cmd d;
  mitcan_pack_cmd(r, c, f);
  if (mitcan_unpack_cmd(r, f, sizeof f, &d) != MITCAN_OK) return 1;
  printf("cmd %d ", id);
  for (int i = 0; i < MITCAN_CMD_LEN; ++i) printf("%02x", f[i]);
  printf(" %.17g %.17g %.17g %.17g %.17g\n", d.p, d.v, d.kp, d.kd, d.t);
  return 0;
}

int main(int argc, char **argv) {
  if (argc > 1 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
    puts("usage: mitcan_frames [N]   (N random command and reply frames, default 200)");
    return 0;
  }
  char *end = NULL;
  const long n = argc > 1 ? strtol(argv[1], &end, 10) : 200;
  if (argc > 2 || (end && (*end || end == argv[1])) || n < 1 || n > 100000000) {
    fprintf(stderr, "mitcan_frames: bad argument '%s' (usage: mitcan_frames [N], N >= 1)\n",
            argv[argc > 2 ? 2 : 1]);
    return 2;
  }
  const mitcan_range *r = mitcan_range_get(MITCAN_COSMOS);
  int bad = 0;
  for (int k = 0; k < n; ++k) {
    const double s = 1.1; /* 10% beyond each range: the codec clamps */
    mitcan_cmd c = {uni(s * r->p_min, s * r->p_max), uni(s * r->v_min, s * r->v_max),
                    uni(r->kp_min, s * r->kp_max), uni(r->kd_min, s * r->kd_max),
                    uni(s * r->t_min, s * r->t_max)};
    bad |= cmd_line(r, 1 + k % 10, &c);
    mitcan_reply rep;
    memset(&rep, 0, sizeof rep);
    rep.id = (uint8_t)(1 + k % 10);
    rep.len = r->reply_len;
    rep.p = uni(r->p_min, r->p_max);
    rep.v = uni(r->v_min, r->v_max);
    rep.t = uni(r->t_min, r->t_max);
    uint8_t f[MITCAN_REPLY_MAX_LEN];
    mitcan_reply d;
    int len = mitcan_pack_reply(r, &rep, f);
    if (len < 0 || mitcan_parse_reply(r, f, (size_t)len, &d) != MITCAN_OK) return 1;
    printf("reply 0 ");
    for (int i = 0; i < len; ++i) printf("%02x", f[i]);
    printf(" %d %.17g %.17g %.17g\n", d.id, d.p, d.v, d.t);
  }
  const mitcan_cmd zero = {0, 0, 0, 0, 0};
  const mitcan_cmd top = {r->p_max, r->v_max, r->kp_max, r->kd_max, r->t_max};
  bad |= cmd_line(r, 1, &zero);
  bad |= cmd_line(r, 2, &top);
  return bad;
}
