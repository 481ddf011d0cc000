// A fake CAN bus behind rtc_can_ops for host tests of the driver's state
// machine (the host kernel has no AF_CAN). Each fd is one bus. Optionally it
// plays MIT drivers: every frame sent to a known motor id queues one reply.
#pragma once

#include <cerrno>
#include <cstring>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mitcan.h"
#include "rtc_can.h"

struct FakeBus {
  struct Bus {
    std::string ifname;
    std::vector<can_filter> filters;
    can_err_mask_t err_mask = 0;
    std::deque<can_frame> rx;  // frames the driver will read
    std::deque<int> rx_errors; // injected recv return codes (<0) before rx
    std::vector<can_frame> tx; // frames the driver wrote
    uint32_t drops = 0;
    int send_error = 0;        // if != 0, send returns this
    bool open = false;
  };
  std::vector<Bus> buses;
  int open_error = 0;            // if != 0, open returns this
  bool auto_reply = true;
  std::set<int> silent;          // motor ids that never reply
  std::map<int, double> pos;     // motor id -> reported position, rad
  const mitcan_range *range = mitcan_range_get(MITCAN_MINI_CHEETAH);
  uint8_t reply_len = 6;
  uint8_t error_code = 0;

  static FakeBus *Self(void *c) { return static_cast<FakeBus *>(c); }

  static int Open(void *c, const char *ifname, const can_filter *f, int nf,
                  can_err_mask_t em, const char **what) {
    FakeBus *s = Self(c);
    if (s->open_error) {
      *what = "socket";
      return s->open_error;
    }
    Bus b;
    b.ifname = ifname;
    b.filters.assign(f, f + nf);
    b.err_mask = em;
    b.open = true;
    s->buses.push_back(b);
    return static_cast<int>(s->buses.size()) - 1;
  }

  static int Send(void *c, int fd, const can_frame *f) {
    FakeBus *s = Self(c);
    Bus &b = s->buses.at(fd);
    if (b.send_error) return b.send_error;
    b.tx.push_back(*f);
    int id = static_cast<int>(f->can_id & CAN_SFF_MASK);
    if (s->auto_reply && !s->silent.count(id)) b.rx.push_back(s->Reply(id));
    return 0;
  }

  static int Recv(void *c, int fd, can_frame *f, uint32_t *drops) {
    Bus &b = Self(c)->buses.at(fd);
    *drops = b.drops;
    if (!b.rx_errors.empty()) {
      int e = b.rx_errors.front();
      b.rx_errors.pop_front();
      return e;
    }
    if (b.rx.empty()) return 0;
    *f = b.rx.front();
    b.rx.pop_front();
    return 1;
  }

  static void Close(void *c, int fd) { Self(c)->buses.at(fd).open = false; }

  // Batched variants (sendmmsg/recvmmsg semantics) built on the per-frame ones.
  static int SendMany(void *c, int fd, const can_frame *f, int n) {
    int k = 0;
    for (; k < n; ++k) {
      int r = Send(c, fd, &f[k]);
      if (r < 0) return k ? k : r;
    }
    return k;
  }

  static int RecvMany(void *c, int fd, can_frame *f, uint8_t *bad, int max, uint32_t *drops) {
    int k = 0;
    for (; k < max; ++k) {
      int r = Recv(c, fd, &f[k], drops);
      if (r == -EMSGSIZE) { bad[k] = 1; continue; }
      if (r < 0) return k ? k : r;
      if (r == 0) break;
      bad[k] = 0;
    }
    return k;
  }

  can_frame Reply(int id) {
    mitcan_reply r{};
    r.id = static_cast<uint8_t>(id);
    r.len = reply_len;
    r.p = pos.count(id) ? pos[id] : 0.01 * id;
    r.error = error_code;
    can_frame f{};
    f.can_id = 0;  // master id
    f.can_dlc = static_cast<uint8_t>(mitcan_pack_reply(range, &r, f.data));
    return f;
  }

  static can_frame Frame(canid_t id, std::vector<uint8_t> data) {
    can_frame f{};
    f.can_id = id;
    f.can_dlc = static_cast<uint8_t>(data.size());
    std::memcpy(f.data, data.data(), data.size() > 8 ? 8 : data.size());
    return f;
  }
};

inline const rtc_can_ops kFakeOps = {FakeBus::Open, FakeBus::Send,
                                     FakeBus::Recv, FakeBus::Close, nullptr, nullptr};
inline const rtc_can_ops kFakeOpsBatched = {FakeBus::Open,  FakeBus::Send,
                                            FakeBus::Recv,  FakeBus::Close,
                                            FakeBus::SendMany, FakeBus::RecvMany};
