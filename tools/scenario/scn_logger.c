/* scn_logger: records LCM traffic to an LCM eventlog (the format lcm-logger writes and
 * lcm-logplayer replays), without dropping. Why not lcm-logger itself: it keeps LCM's
 * default subscription queue of 30 messages, and on this loaded 2-core machine a lockstep
 * run (4 channels x ~3000 periods/s) lost 1-5 % of the messages in it (kernel UDP drop
 * counters unchanged), so two identical runs analysed differently. Here the queue is
 * unlimited and each message is written in the handler.
 *
 * usage: scn_logger --lcm-url URL --channel REGEX FILE   (SIGINT/SIGTERM: flush, exit 0)
 * Exit: 0 ok, 2 usage or set-up (LCM, file), 4 write failure. */
#define _GNU_SOURCE
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/time.h>

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

typedef struct {
  lcm_eventlog_t *log;
  long long n, errors;
} logger;

static long long now_us(void) {
  struct timeval tv;
  gettimeofday(&tv, NULL);
  return (long long)tv.tv_sec * 1000000LL + tv.tv_usec;
}

static void on_msg(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  logger *lg = u;
  lcm_eventlog_event_t ev;
  memset(&ev, 0, sizeof ev);
  ev.timestamp = rb->recv_utime;
  ev.channellen = (int32_t)strlen(ch);
  ev.datalen = (int32_t)rb->data_size;
  ev.channel = (char *)ch;
  ev.data = rb->data;
  if (lcm_eventlog_write_event(lg->log, &ev) != 0) lg->errors++;
  lg->n++;
}

int main(int argc, char **argv) {
  const char *url = NULL, *chan = ".*", *path = NULL;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      puts("usage: scn_logger --lcm-url URL [--channel REGEX] FILE   (an LCM event log; SIGINT/SIGTERM: flush, exit 0)");
      return 0;
    }
    if (!strcmp(argv[i], "--lcm-url") && i + 1 < argc) url = argv[++i];
    else if (!strcmp(argv[i], "--channel") && i + 1 < argc) chan = argv[++i];
    else if (argv[i][0] != '-' && !path) path = argv[i];
    else {
      fprintf(stderr, "scn_logger: bad argument '%s' (usage: --lcm-url URL --channel RE FILE)\n", argv[i]);
      return 2;
    }
  }
  if (!path) {
    fprintf(stderr, "scn_logger: no output file given\n");
    return 2;
  }
  logger lg = {lcm_eventlog_create(path, "w"), 0, 0};
  if (!lg.log) {
    fprintf(stderr, "scn_logger: cannot create '%s'\n", path);
    return 2;
  }
  lcm_t *lcm = lcm_create(url);
  if (!lcm) {
    fprintf(stderr, "scn_logger: cannot open LCM at '%s'\n", url ? url : "(default)");
    return 2;
  }
  lcm_subscription_t *s = lcm_subscribe(lcm, chan, on_msg, &lg);
  if (!s || lcm_subscription_set_queue_capacity(s, 0) != 0) {
    fprintf(stderr, "scn_logger: cannot subscribe to '%s'\n", chan);
    return 2;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  long long last_flush = now_us();
  while (!g_stop) {
    lcm_handle_timeout(lcm, 50);
    if (now_us() - last_flush > 100000) { /* readers follow the file (progress) */
      fflush(lg.log->f);
      last_flush = now_us();
    }
  }
  while (lcm_handle_timeout(lcm, 0) > 0) {
  }
  lcm_eventlog_destroy(lg.log);
  lcm_destroy(lcm);
  fprintf(stderr, "scn_logger: %lld messages, %lld write errors\n", lg.n, lg.errors);
  return lg.errors ? 4 : 0;
}
