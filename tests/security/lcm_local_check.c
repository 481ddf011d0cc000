/* The source filter of rt_control/lcm_local on real sockets, for lcm_local_loopback.sh.
 *   lcm_local_check lcm URL            arm the filter, create the LCM (udpm) and subscribe
 *                                      (LCM's self test: its own multicast must come
 *                                      back), lock, publish one message and hear it:
 *                                      exit 0 if heard within 2 s, else 1
 *   lcm_local_check count PORT SECONDS arm the filter, bind a UDP socket to 0.0.0.0:PORT,
 *                                      print how many datagrams it got in SECONDS
 * One line on stdout either way. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "lcm_local.h"

static int g_heard;

static void on_ping(const lcm_recv_buf_t *rb, const char *channel, void *user) {
  (void)channel, (void)user;
  if (rb->data_size == 4 && !memcmp(rb->data, "ping", 4)) g_heard = 1;
}

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int run_lcm(const char *url) {
  lcm_local_arm();
  lcm_t *lcm = lcm_create(url);
  if (!lcm) {
    printf("lcm_local_check: lcm_create(%s) failed\n", url);
    return 1;
  }
  if (!lcm_subscribe(lcm, "LCM_LOCAL_PING", on_ping, NULL)) {
    printf("lcm_local_check: lcm_subscribe failed (LCM's udpm self test did not hear itself)\n");
    lcm_destroy(lcm);
    return 1;
  }
  char err[128];
  const int locked = lcm_local_lock(2, err, sizeof err);
  if (locked < 0) {
    printf("lcm_local_check: %s\n", err);
    lcm_destroy(lcm);
    return 1;
  }
  lcm_publish(lcm, "LCM_LOCAL_PING", "ping", 4);
  for (const double end = now_s() + 2.0; !g_heard && now_s() < end;) lcm_handle_timeout(lcm, 100);
  printf("lcm_local_check: %d sockets filtered, own message %s\n", locked, g_heard ? "heard" : "NOT heard");
  lcm_destroy(lcm);
  return g_heard ? 0 : 1;
}

static int run_count(int port, double seconds) {
  lcm_local_arm();
  const int fd = socket(AF_INET, SOCK_DGRAM, 0), one = 1;
  struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
  if (fd < 0 || setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) ||
      bind(fd, (const struct sockaddr *)&a, sizeof a)) {
    perror("lcm_local_check: socket");
    return 1;
  }
  int n = 0;
  char buf[2048];
  for (const double end = now_s() + seconds; now_s() < end;) {
    struct pollfd p = {.fd = fd, .events = POLLIN};
    if (poll(&p, 1, 100) == 1 && recv(fd, buf, sizeof buf, 0) >= 0) ++n;
  }
  printf("%d\n", n);
  close(fd);
  return 0;
}

int main(int argc, char **argv) {
  if (argc == 3 && !strcmp(argv[1], "lcm")) return run_lcm(argv[2]);
  if (argc == 4 && !strcmp(argv[1], "count")) return run_count(atoi(argv[2]), atof(argv[3]));
  fprintf(stderr, "usage: lcm_local_check lcm URL | count PORT SECONDS\n");
  return 2;
}
