/* Source-address filter on the process's UDP sockets: see lcm_local.h. */
#define _GNU_SOURCE
#include "lcm_local.h"

#include <arpa/inet.h>
#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <ifaddrs.h>
#include <linux/filter.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

#define MAX_ADDRS 48

/* This host's IPv4 addresses into a (host order), and the loopback device's index. */
static int local_addrs(uint32_t *a, int cap, unsigned *lo_index) {
  struct ifaddrs *ifs = NULL, *i;
  int n = 0;
  *lo_index = 0;
  if (getifaddrs(&ifs) != 0) return 0;
  for (i = ifs; i; i = i->ifa_next) {
    if ((i->ifa_flags & IFF_LOOPBACK) && !*lo_index) *lo_index = if_nametoindex(i->ifa_name);
    if (n < cap && i->ifa_addr && i->ifa_addr->sa_family == AF_INET)
      a[n++] = ntohl(((const struct sockaddr_in *)i->ifa_addr)->sin_addr.s_addr);
  }
  freeifaddrs(ifs);
  return n;
}

/* The filter accepts a datagram this host sent, known by where it arrived or by its source:
 *   ld ifindex; jeq lo -> accept         arrived on the loopback device, which only this
 *                                        network namespace's own traffic enters;
 *   ld pkttype; jeq LOOPBACK -> accept   a multicast copy the IP stack looped back from a
 *                                        real device;
 *   ld [net + 12]; jeq each local address -> accept; and 0xff000000; jeq 127/8 -> accept;
 *   drop.
 * A host with no IPv4 address of link scope or wider (only lo's 127.0.0.1, host scope)
 * sends multicast from 0.0.0.0: the kernel picks a multicast source of at most the route's
 * link scope. The first two tests accept those datagrams; the source test alone drops
 * them, and LCM's udpm self test fails. A datagram from outside arrives on a real device
 * as host, broadcast or multicast packet type, and one claiming a local or loopback source
 * is dropped by the kernel (martian). ifindex goes first: classic BPF starts with A = 0, and the kernel ends the
 * program with A when a packet has no device. */
static struct sock_filter g_prog[MAX_ADDRS + 10];
static struct sock_fprog g_fprog;
static volatile int g_armed;

static void build_filter(void) {
  uint32_t addr[MAX_ADDRS];
  unsigned lo_index;
  const int na = local_addrs(addr, MAX_ADDRS, &lo_index);
  const int n_ins = 4 + 1 + na + 4; /* 2 x (ld, jeq), ld, na x jeq, and, jeq, ret 0, ret -1 */
  int k = 0;
#define JEQ_ACCEPT(v) /* to the last instruction (accept) */ \
  (g_prog[k] = (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, (v), (uint8_t)(n_ins - 2 - k), 0), ++k)
  g_prog[k++] = (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, (uint32_t)SKF_AD_OFF + SKF_AD_IFINDEX);
  JEQ_ACCEPT(lo_index);
  g_prog[k++] = (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, (uint32_t)SKF_AD_OFF + SKF_AD_PKTTYPE);
  JEQ_ACCEPT(PACKET_LOOPBACK);
  g_prog[k++] = (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, (uint32_t)SKF_NET_OFF + 12);
  for (int i = 0; i < na; ++i) JEQ_ACCEPT(addr[i]);
#undef JEQ_ACCEPT
  g_prog[k++] = (struct sock_filter)BPF_STMT(BPF_ALU | BPF_AND | BPF_K, 0xff000000u);
  g_prog[k++] = (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, 0x7f000000u, 1, 0);
  g_prog[k++] = (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, 0);
  g_prog[k++] = (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, 0xffffffffu);
  g_fprog.len = (unsigned short)k;
  g_fprog.filter = g_prog;
}

static int is_udp4(int fd) {
  int dom = 0, type = 0;
  socklen_t l1 = sizeof dom, l2 = sizeof type;
  return getsockopt(fd, SOL_SOCKET, SO_DOMAIN, &dom, &l1) == 0 &&
         getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &l2) == 0 && dom == AF_INET && type == SOCK_DGRAM;
}

void lcm_local_arm(void) {
  build_filter();
  g_armed = 1;
}

/* Interposes libc's bind for this process (liblcm's calls resolve here): while armed, an
 * IPv4 UDP socket gets the filter before it is bound, so no datagram is ever queued on it
 * unfiltered. A socket the filter cannot be attached to is not bound. */
int bind(int fd, const struct sockaddr *a, socklen_t len) {
  static int (*real_bind)(int, const struct sockaddr *, socklen_t);
  if (!real_bind) real_bind = (int (*)(int, const struct sockaddr *, socklen_t))dlsym(RTLD_NEXT, "bind");
  if (!real_bind) {
    errno = ENOSYS;
    return -1;
  }
  if (g_armed && a && a->sa_family == AF_INET && is_udp4(fd) &&
      setsockopt(fd, SOL_SOCKET, SO_ATTACH_FILTER, &g_fprog, sizeof g_fprog) != 0) {
    errno = EACCES;
    return -1;
  }
  return real_bind(fd, a, len);
}

int lcm_local_lock(int min_sockets, char *err, int errlen) {
  if (!g_armed) build_filter();
  struct sock_fprog fp = g_fprog;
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
    if (!is_udp4((int)fd)) continue;
    if (setsockopt((int)fd, SOL_SOCKET, SO_ATTACH_FILTER, &fp, sizeof fp) == 0) ++locked;
    else ++failed;
  }
  closedir(d);
  if (failed || locked < min_sockets || locked == 0) {
    if (failed) snprintf(err, (size_t)errlen, "lcm_local: SO_ATTACH_FILTER failed");
    else snprintf(err, (size_t)errlen, "lcm_local: %d IPv4 UDP socket(s) to lock, expected %d",
                  locked, min_sockets);
    return -1;
  }
  return locked;
}
