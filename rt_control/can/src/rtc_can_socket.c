/* The real SocketCAN operations: the can-utils sequence (socket,
 * if_nametoindex, filters, bind), every call checked. */
#define _GNU_SOURCE
#include <errno.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "rtc_can.h"

static int fail(int fd, const char **failed_call, const char *what) {
  int e = errno ? errno : EIO;
  *failed_call = what;
  if (fd >= 0) close(fd);
  return -e;
}

static int set_opts(int fd, const struct can_filter *flt, int nflt,
                    can_err_mask_t em, const char **what) {
  const int one = 1;
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt,
                 (socklen_t)(nflt * (int)sizeof *flt)) < 0) {
    *what = "setsockopt(CAN_RAW_FILTER)";
    return -1;
  }
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em) < 0) {
    *what = "setsockopt(CAN_RAW_ERR_FILTER)";
    return -1;
  }
  /* Loopback stays on (the kernel default, set explicitly): with it off, the
   * other sockets on this host (emulated drivers, candump) miss our frames. */
  if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &one, sizeof one) < 0) {
    *what = "setsockopt(CAN_RAW_LOOPBACK)";
    return -1;
  }
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0) {
    *what = "setsockopt(SO_RXQ_OVFL)";
    return -1;
  }
  return 0;
}

static int sc_open(void *ctx, const char *ifname, const struct can_filter *flt,
                   int nflt, can_err_mask_t em, const char **failed_call) {
  (void)ctx;
  errno = 0;
  int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return fail(-1, failed_call, "socket(PF_CAN, SOCK_RAW, CAN_RAW)");
  unsigned idx = if_nametoindex(ifname);
  if (idx == 0) return fail(fd, failed_call, "if_nametoindex");
  const char *what = NULL;
  if (set_opts(fd, flt, nflt, em, &what) < 0) return fail(fd, failed_call, what);
  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = (int)idx;
  if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
    return fail(fd, failed_call, "bind");
  }
  return fd;
}

static int sc_send(void *ctx, int fd, const struct can_frame *f) {
  (void)ctx;
  ssize_t n = write(fd, f, sizeof *f);
  if (n < 0) return -errno;
  return n == (ssize_t)CAN_MTU ? 0 : -EIO;
}

static int sc_recv(void *ctx, int fd, struct can_frame *f, uint32_t *drops) {
  (void)ctx;
  struct iovec iov = {f, sizeof *f};
  char ctrl[CMSG_SPACE(sizeof(uint32_t))];
  struct msghdr mh;
  memset(&mh, 0, sizeof mh);
  mh.msg_iov = &iov;
  mh.msg_iovlen = 1;
  mh.msg_control = ctrl;
  mh.msg_controllen = sizeof ctrl;
  ssize_t n = recvmsg(fd, &mh, MSG_DONTWAIT);
  if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -errno;
  for (struct cmsghdr *c = CMSG_FIRSTHDR(&mh); c; c = CMSG_NXTHDR(&mh, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      memcpy(drops, CMSG_DATA(c), sizeof *drops);
    }
  }
  if (n != (ssize_t)CAN_MTU || (mh.msg_flags & MSG_TRUNC)) return -EMSGSIZE;
  return 1;
}

static int sc_send_many(void *ctx, int fd, const struct can_frame *f, int n) {
  (void)ctx;
  struct mmsghdr mm[RTC_CAN_MAX_MOTORS];
  struct iovec iov[RTC_CAN_MAX_MOTORS];
  if (n > RTC_CAN_MAX_MOTORS) n = RTC_CAN_MAX_MOTORS;
  memset(mm, 0, sizeof mm[0] * (size_t)n);
  for (int k = 0; k < n; ++k) {
    iov[k].iov_base = (void *)&f[k];
    iov[k].iov_len = sizeof f[k];
    mm[k].msg_hdr.msg_iov = &iov[k];
    mm[k].msg_hdr.msg_iovlen = 1;
  }
  int r = sendmmsg(fd, mm, (unsigned)n, MSG_DONTWAIT);
  return r < 0 ? -errno : r;
}

/* recvmmsg with one SO_RXQ_OVFL control buffer per frame; the last one that
 * carries the counter wins (it is cumulative). */
static int sc_recv_many(void *ctx, int fd, struct can_frame *f, uint8_t *bad, int max,
                        uint32_t *drops) {
  (void)ctx;
  struct mmsghdr mm[RTC_CAN_RX_BATCH];
  struct iovec iov[RTC_CAN_RX_BATCH];
  char ctrl[RTC_CAN_RX_BATCH][CMSG_SPACE(sizeof(uint32_t))];
  if (max > RTC_CAN_RX_BATCH) max = RTC_CAN_RX_BATCH;
  memset(mm, 0, sizeof mm[0] * (size_t)max);
  for (int k = 0; k < max; ++k) {
    iov[k].iov_base = &f[k];
    iov[k].iov_len = sizeof f[k];
    mm[k].msg_hdr.msg_iov = &iov[k];
    mm[k].msg_hdr.msg_iovlen = 1;
    mm[k].msg_hdr.msg_control = ctrl[k];
    mm[k].msg_hdr.msg_controllen = sizeof ctrl[k];
  }
  int r = recvmmsg(fd, mm, (unsigned)max, MSG_DONTWAIT, NULL);
  if (r < 0) return (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -errno;
  for (int k = 0; k < r; ++k) {
    struct msghdr *h = &mm[k].msg_hdr;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(h); c; c = CMSG_NXTHDR(h, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        memcpy(drops, CMSG_DATA(c), sizeof *drops);
      }
    }
    bad[k] = mm[k].msg_len != CAN_MTU || (h->msg_flags & MSG_TRUNC);
  }
  return r;
}

static void sc_close(void *ctx, int fd) {
  (void)ctx;
  close(fd);
}

const rtc_can_ops rtc_can_socketcan_ops = {sc_open, sc_send, sc_recv, sc_close,
                                           sc_send_many, sc_recv_many};
