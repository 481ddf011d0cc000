#include "can_motors.hpp"

#include <cerrno>
#include <cstring>

namespace simb {

std::string CanMotors::open(const std::string& if_list, const rtc_can_ops* ops, void* ctx) {
  ops_ = ops;
  ctx_ = ctx;
  can_filter filters[kMotors];
  for (int i = 0; i < kMotors; ++i) filters[i] = {static_cast<canid_t>(i + 1), CAN_SFF_MASK};
  size_t p = 0;
  while (p <= if_list.size()) {
    size_t e = if_list.find(',', p);
    if (e == std::string::npos) e = if_list.size();
    const std::string name = if_list.substr(p, e - p);
    if (name.empty() || name.size() >= RTC_CAN_IFNAMSIZ)
      return "--can-if '" + if_list + "': interface names must be 1..15 characters";
    const char* what = "open";
    int fd = ops_->open(ctx_, name.c_str(), filters, kMotors, 0, &what);
    if (fd < 0) return name + ": " + what + ": " + std::strerror(-fd);
    fds_.push_back(fd);
    p = e + 1;
  }
  return "";
}

CanMotors::~CanMotors() {
  for (int fd : fds_) ops_->close(ctx_, fd);
}

bool CanMotors::drain() {
  for (size_t b = 0; b < fds_.size(); ++b) {
    for (int k = 0; k < 256; ++k) {
      can_frame f;
      uint32_t drops = 0;
      const int r = ops_->recv(ctx_, fds_[b], &f, &drops);
      if (r == 0) break;
      if (r == -EMSGSIZE) { ++c_.ignored; continue; }
      if (r < 0) return false;
      handle(static_cast<int>(b), f);
    }
  }
  return true;
}

void CanMotors::handle(int b, const can_frame& f) {
  ++c_.rx;
  const int id = static_cast<int>(f.can_id & CAN_SFF_MASK);
  if ((f.can_id & (CAN_ERR_FLAG | CAN_RTR_FLAG | CAN_EFF_FLAG)) || id < 1 || id > kMotors ||
      f.can_dlc != MITCAN_CMD_LEN) {
    ++c_.ignored;
    return;
  }
  Motor& m = m_[id - 1];
  const mitcan_range* r = mitcan_range_get(MITCAN_COSMOS);
  m.last_rx_t = now_;
  switch (mitcan_special_kind(f.data, f.can_dlc)) {
    case MITCAN_SPECIAL_ENTER: m.enabled = true; ++c_.specials; break;
    case MITCAN_SPECIAL_EXIT: m.enabled = false; m.cmd = mitcan_cmd{}; ++c_.specials; break;
    case MITCAN_SPECIAL_ZERO: m.zero_pending = true; ++c_.specials; break;
    default:
      if (mitcan_unpack_cmd(r, f.data, f.can_dlc, &m.cmd) != 0) { ++c_.ignored; return; }
      ++c_.commands;
  }
  m.bus = b;
  m.frames++;
}

void CanMotors::set_time(double t) {
  now_ = t;
  for (Motor& m : m_) {
    if (!m.enabled || now_ - m.last_rx_t <= kWatchdogS) continue;
    m.enabled = false;  // as the firmware: out of motor mode, no torque until FC
    m.cmd = mitcan_cmd{};
    ++c_.watchdog_exits;
  }
}

bool CanMotors::all_received() const {
  for (const Motor& m : m_)
    if (m.frames == 0) return false;
  return true;
}

void CanMotors::command(long long seq, cosmos_joint_cmd_t* out) const {
  std::memset(out, 0, sizeof *out);
  out->seq = seq;
  for (int j = 0; j < kMotors; ++j) {
    const Motor& m = m_[j];
    if (!m.enabled) continue;  // out of motor mode: no torque
    out->tau_ff[j] = m.cmd.t;
    out->q_des[j] = m.cmd.p + m.offset;
    out->qd_des[j] = m.cmd.v;
    out->kp[j] = m.cmd.kp;
    out->kd[j] = m.cmd.kd;
  }
}

void CanMotors::reply_and_next_period(const cosmos_robot_state_t& s) {
  const mitcan_range* r = mitcan_range_get(MITCAN_COSMOS);
  for (int j = 0; j < kMotors; ++j) {
    Motor& m = m_[j];
    if (m.zero_pending && !m.enabled) m.offset = s.q[j];
    m.zero_pending = false;
    mitcan_reply rep{};
    rep.id = static_cast<uint8_t>(j + 1);
    rep.len = r->reply_len;
    rep.p = s.q[j] - m.offset;
    rep.v = s.qd[j];
    rep.t = s.tau[j];
    can_frame f{};
    f.can_id = 0;  // master id
    f.can_dlc = static_cast<uint8_t>(mitcan_pack_reply(r, &rep, f.data));
    for (; m.frames > 0; --m.frames) {
      if (ops_->send(ctx_, fds_[m.bus], &f) == 0) ++c_.replies;
      else ++c_.send_fail;
    }
  }
}

}  // namespace simb
