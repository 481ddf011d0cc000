/* Source-address filter on the process's UDP sockets: see lcm_local.h. */
#define _GNU_SOURCE
#include "lcm_local.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <ifaddrs.h>
#include <linux/filter.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

#define MAX_ADDRS 48

static int local_addrs(uint32_t *a, int cap) {
  struct ifaddrs *ifs = NULL, *i;
  int n = 0;
  if (getifaddrs(&ifs) != 0) return 0;
  for (i = ifs; i && n < cap; i = i->ifa_next)
    if (i->ifa_addr && i->ifa_addr->sa_family == AF_INET)
      a[n++] = ntohl(((const struct sockaddr_in *)i->ifa_addr)->sin_addr.s_addr);
  freeifaddrs(ifs);
  return n;
}

int lcm_local_lock(char *err, int errlen) {
  uint32_t addr[MAX_ADDRS];
  const int na = local_addrs(addr, MAX_ADDRS);
  /* ld [net + 12] (IPv4 source, host order); jeq each local address -> accept;
   * and 0xff000000; jeq 127/8 -> accept; drop. */
  struct sock_filter prog[MAX_ADDRS + 6];
  int k = 0;
  const int n_ins = 1 + na + 4; /* ld, na x jeq, and, jeq, ret 0, ret -1 */
  prog[k++] = (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, (uint32_t)SKF_NET_OFF + 12);
  for (int i = 0; i < na; ++i) /* jump to the last instruction (accept) */
    prog[k] = (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, addr[i],
                                           (uint8_t)(n_ins - 1 - k - 1), 0), ++k;
  prog[k++] = (struct sock_filter)BPF_STMT(BPF_ALU | BPF_AND | BPF_K, 0xff000000u);
  prog[k++] = (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, 0x7f000000u, 1, 0);
  prog[k++] = (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, 0);
  prog[k++] = (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, 0xffffffffu);
  struct sock_fprog fp = {(unsigned short)k, prog};
  DIR *d = opendir("/proc/self/fd");
  if (!d) {
    snprintf(err, (size_t)errlen, "lcm_local: cannot list /proc/self/fd");
    return -1;
  }
  int locked = 0, failed = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    char *end;
    long fd = strtol(e->d_name, &end, 10);
    if (*end || fd < 0 || fd == dirfd(d)) continue;
    int dom = 0, type = 0;
    socklen_t l1 = sizeof dom, l2 = sizeof type;
    if (getsockopt((int)fd, SOL_SOCKET, SO_DOMAIN, &dom, &l1) != 0 ||
        getsockopt((int)fd, SOL_SOCKET, SO_TYPE, &type, &l2) != 0 || dom != AF_INET ||
        type != SOCK_DGRAM)
      continue;
    if (setsockopt((int)fd, SOL_SOCKET, SO_ATTACH_FILTER, &fp, sizeof fp) == 0) ++locked;
    else ++failed;
  }
  closedir(d);
  if (failed || locked == 0) {
    snprintf(err, (size_t)errlen, "lcm_local: %s", failed ? "SO_ATTACH_FILTER failed"
                                                          : "no IPv4 UDP socket to lock (not udpm?)");
    return -1;
  }
  return locked;
}
