/* MIT-mode motor driver state machine. See rtc_can.h. Socket calls go
 * through d->ops; nothing here allocates, prints or blocks after init. */
#include "rtc_can.h"

#include <errno.h>
#include <linux/can/error.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

unsigned rtc_can_frame_bits(unsigned n) {
  if (n > 8) n = 8;
  return 47u + 8u * n + (34u + 8u * n - 1u) / 4u;
}

void rtc_can_cfg_default(rtc_can_cfg *cfg) {
  memset(cfg, 0, sizeof *cfg);
  cfg->rate_hz = 1000.0;
  cfg->miss_ticks = RTC_CAN_DEFAULT_MISS_TICKS;
  cfg->master_id = 0;
  cfg->damp_kd = RTC_CAN_DEFAULT_DAMP_KD;
}

const char *rtc_can_fault_name(uint32_t bit) {
  switch (bit) {
    case RTC_CAN_FAULT_NO_REPLY: return "no-reply";
    case RTC_CAN_FAULT_BUS_OFF: return "bus-off";
    case RTC_CAN_FAULT_CONTROLLER: return "controller";
    case RTC_CAN_FAULT_MOTOR_ERROR: return "motor-error";
    case RTC_CAN_FAULT_BAD_INPUT: return "bad-input";
    case RTC_CAN_FAULT_SEND: return "send";
    case RTC_CAN_FAULT_RECV: return "recv";
    default: return "?";
  }
}

__attribute__((format(printf, 3, 4)))
static void say(char *msg, size_t n, const char *fmt, ...) {
  if (!msg || n == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, n, fmt, ap);
  va_end(ap);
}

static uint8_t motor_reply_len(const rtc_can_motor_cfg *m) {
  const mitcan_range *r = mitcan_range_get(m->type);
  return m->reply_len ? m->reply_len : (r ? r->reply_len : 0);
}

static rtc_can_err check_motor(const rtc_can_cfg *c, int i, char *msg,
                               size_t n) {
  const rtc_can_motor_cfg *m = &c->motor[i];
  uint8_t rl = motor_reply_len(m);
  if (m->bus >= c->n_buses) {
    say(msg, n, "motor %d: bus index %u but only %d buses", i, m->bus, c->n_buses);
  } else if (m->id == 0 || m->id > CAN_SFF_MASK || m->id == c->master_id) {
    say(msg, n, "motor %d: CAN id %u must be 1..2047 and not the master id %u",
        i, m->id, c->master_id);
  } else if (!mitcan_range_get(m->type)) {
    say(msg, n, "motor %d: unknown actuator type %d", i, (int)m->type);
  } else if (rl < MITCAN_REPLY_MIN_LEN || rl > MITCAN_REPLY_MAX_LEN) {
    say(msg, n, "motor %d: reply length %u must be 6, 7 or 8", i, rl);
  } else {
    for (int j = 0; j < i; ++j) {
      if (c->motor[j].bus == m->bus && c->motor[j].id == m->id) {
        say(msg, n, "motors %d and %d both have CAN id %u on bus %u", j, i,
            m->id, m->bus);
        return RTC_CAN_EINVAL;
      }
    }
    return RTC_CAN_OK;
  }
  return RTC_CAN_EINVAL;
}

static rtc_can_err check_bus_load(const rtc_can_cfg *c, int b, char *msg,
                                  size_t n) {
  double bits = 0.0;
  int count = 0;
  for (int i = 0; i < c->n_motors; ++i) {
    if (c->motor[i].bus != b) continue;
    bits += rtc_can_frame_bits(MITCAN_CMD_LEN) +
            rtc_can_frame_bits(motor_reply_len(&c->motor[i]));
    ++count;
  }
  const double load = bits * c->rate_hz, limit = RTC_CAN_MAX_LOAD * c->bus[b].bitrate;
  if (load < limit) return RTC_CAN_OK;
  say(msg, n,
      "bus %d (%s): %d motors x (command + reply, worst case %.0f bits) x "
      "%.0f Hz = %.0f bit/s is %.1f%% of %u bit/s, over the %.0f%% limit: "
      "move motors to another bus or lower the rate",
      b, c->bus[b].ifname, count, bits, c->rate_hz, load,
      100.0 * load / c->bus[b].bitrate, (unsigned)c->bus[b].bitrate,
      100.0 * RTC_CAN_MAX_LOAD);
  return RTC_CAN_EBUSLOAD;
}

static rtc_can_err check_buses(const rtc_can_cfg *c, char *msg, size_t n) {
  for (int b = 0; b < c->n_buses; ++b) {
    const char *z = memchr(c->bus[b].ifname, '\0', RTC_CAN_IFNAMSIZ);
    size_t len = z ? (size_t)(z - c->bus[b].ifname) : RTC_CAN_IFNAMSIZ;
    if (len == 0 || len == RTC_CAN_IFNAMSIZ) {
      say(msg, n, "bus %d: interface name empty or longer than %d", b,
          RTC_CAN_IFNAMSIZ - 1);
      return RTC_CAN_EINVAL;
    }
    if (c->bus[b].bitrate == 0) {
      say(msg, n, "bus %d (%s): bitrate is 0", b, c->bus[b].ifname);
      return RTC_CAN_EINVAL;
    }
  }
  return RTC_CAN_OK;
}

rtc_can_err rtc_can_check_config(const rtc_can_cfg *c, char *msg, size_t n) {
  say(msg, n, "ok");
  if (!c) return RTC_CAN_EINVAL;
  if (c->n_buses < 1 || c->n_buses > RTC_CAN_MAX_BUSES ||
      c->n_motors < 1 || c->n_motors > RTC_CAN_MAX_MOTORS) {
    say(msg, n, "need 1..%d buses and 1..%d motors, got %d and %d",
        RTC_CAN_MAX_BUSES, RTC_CAN_MAX_MOTORS, c->n_buses, c->n_motors);
    return RTC_CAN_EINVAL;
  }
  if (!(c->rate_hz > 0.0) || c->miss_ticks < 1 || c->master_id > CAN_SFF_MASK ||
      !(c->damp_kd >= 0.0 && c->damp_kd < 1e9)) {
    say(msg, n, "rate_hz must be > 0, miss_ticks >= 1, master id <= 2047, damp_kd finite >= 0");
    return RTC_CAN_EINVAL;
  }
  rtc_can_err e = check_buses(c, msg, n);
  for (int i = 0; e == RTC_CAN_OK && i < c->n_motors; ++i) {
    e = check_motor(c, i, msg, n);
  }
  for (int b = 0; e == RTC_CAN_OK && b < c->n_buses; ++b) {
    e = check_bus_load(c, b, msg, n);
  }
  return e;
}

/* Kernel filters: the master id (replies) and each motor id on this bus
 * (firmwares that reply with their own id). Standard ids only; RTR frames
 * pass so that they are counted as malformed. */
static int bus_filters(const rtc_can_cfg *c, int b, struct can_filter *f) {
  int k = 0;
  f[k].can_id = c->master_id;
  f[k++].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG;
  for (int i = 0; i < c->n_motors; ++i) {
    if (c->motor[i].bus != b) continue;
    f[k].can_id = c->motor[i].id;
    f[k++].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG;
  }
  return k;
}

static void close_buses(rtc_can *d, int upto) {
  for (int b = 0; b < upto; ++b) {
    if (d->bus[b].fd >= 0) d->ops->close(d->ops_ctx, d->bus[b].fd);
    d->bus[b].fd = -1;
  }
}

static void init_motors(rtc_can *d) {
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    d->motor[i].range = mitcan_range_get(d->cfg.motor[i].type);
    d->motor[i].reply_len = motor_reply_len(&d->cfg.motor[i]);
  }
}

rtc_can_err rtc_can_init(rtc_can *d, const rtc_can_cfg *cfg,
                         const rtc_can_ops *ops, void *ctx, char *msg,
                         size_t n) {
  if (!d || !ops) return RTC_CAN_EINVAL;
  memset(d, 0, sizeof *d);
  rtc_can_err e = rtc_can_check_config(cfg, msg, n);
  if (e != RTC_CAN_OK) return e;
  d->cfg = *cfg;
  d->ops = ops;
  d->ops_ctx = ctx;
  init_motors(d);
  for (int b = 0; b < RTC_CAN_MAX_BUSES; ++b) d->bus[b].fd = -1;
  struct can_filter flt[RTC_CAN_MAX_MOTORS + 1];
  for (int b = 0; b < cfg->n_buses; ++b) {
    const char *what = "open";
    int nf = bus_filters(cfg, b, flt);
    int fd = ops->open(ctx, cfg->bus[b].ifname, flt, nf, CAN_ERR_MASK, &what);
    if (fd < 0) {
      say(msg, n, "%s: %s: %s", cfg->bus[b].ifname, what, strerror(-fd));
      close_buses(d, b);
      return RTC_CAN_EOPEN;
    }
    d->bus[b].fd = fd;
  }
  d->open = 1;
  return RTC_CAN_OK;
}

void rtc_can_close(rtc_can *d) {
  if (!d || !d->open) return;
  close_buses(d, d->cfg.n_buses);
  d->open = 0;
}

rtc_can_err rtc_can_request_seq(rtc_can *d, rtc_can_request req) {
  if (d->pending != RTC_CAN_REQ_NONE) return RTC_CAN_ESTATE;
  if (req == RTC_CAN_REQ_ZERO && d->mode == RTC_CAN_ENABLED) return RTC_CAN_ESTATE;
  d->pending = req;
  return RTC_CAN_OK;
}

int rtc_can_decode_error(const struct can_frame *f, rtc_can_bus_error *o) {
  if (!(f->can_id & CAN_ERR_FLAG)) return 0;
  memset(o, 0, sizeof *o);
  o->classes = f->can_id & CAN_ERR_MASK;
  if (o->classes & CAN_ERR_BUSOFF) o->faults |= RTC_CAN_FAULT_BUS_OFF;
  if (o->classes & CAN_ERR_CRTL) {
    o->ctrl = f->data[1];
    const uint8_t bad = CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW |
                        CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE;
    if (o->ctrl & bad) o->faults |= RTC_CAN_FAULT_CONTROLLER;
    else o->warns |= RTC_CAN_WARN_CTRL;
  }
  if (o->classes & CAN_ERR_ACK) o->warns |= RTC_CAN_WARN_ACK;
  if (o->classes & (CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_PROT |
                    CAN_ERR_TRX | CAN_ERR_BUSERROR)) {
    o->warns |= RTC_CAN_WARN_BUS_ERROR;
  }
  if (o->classes & CAN_ERR_RESTARTED) o->warns |= RTC_CAN_WARN_RESTARTED;
  return 1;
}

static void latch_motor(rtc_can *d, int i, uint32_t mfault, uint32_t fault) {
  rtc_can_motor *m = &d->motor[i];
  if (!m->st.faults) {
    m->st.fault_tick = d->tick;
    m->st.fault_last_reply_tick = m->st.last_reply_tick;
    m->st.fault_unanswered_tick = m->outstanding ? m->oldest_tick : d->tick;
  }
  m->st.faults |= mfault;
  d->faults |= fault;
}

static int find_motor(const rtc_can *d, int b, uint16_t id) {
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    if (d->cfg.motor[i].bus == b && d->cfg.motor[i].id == id) return i;
  }
  return -1;
}

/* A data frame on bus b: reply on the master id (motor id in data[0]) or on
 * the motor's own id (then data[0] must repeat it). */
static void on_reply(rtc_can *d, int b, const struct can_frame *f) {
  rtc_can_bus_stats *st = &d->bus[b].st;
  if (f->can_id & (CAN_RTR_FLAG | CAN_EFF_FLAG)) { ++st->rx_malformed; return; }
  if (f->can_dlc < MITCAN_REPLY_MIN_LEN || f->can_dlc > MITCAN_REPLY_MAX_LEN) {
    ++st->rx_badlen;
    return;
  }
  const uint16_t cid = (uint16_t)(f->can_id & CAN_SFF_MASK);
  int i = find_motor(d, b, f->data[0]);
  if (i < 0 || (cid != d->cfg.master_id && cid != f->data[0])) {
    ++st->rx_unknown;
    return;
  }
  rtc_can_motor *m = &d->motor[i];
  if (mitcan_parse_reply(m->range, f->data, f->can_dlc, &m->last) != MITCAN_OK) {
    ++st->rx_badlen;
    return;
  }
  ++st->rx_reply;
  ++m->st.rx_reply;
  m->st.last_reply_tick = d->tick;
  m->got_reply = 1;
  if (m->outstanding) {
    --m->outstanding;
    ++m->oldest_tick; /* one frame per tick: the next one is now the oldest */
  } else {
    ++st->rx_unsolicited;
  }
  if (m->last.has_temp && m->last.error != MITCAN_ERR_NONE) {
    latch_motor(d, i, RTC_CAN_MFAULT_MOTOR_ERROR, RTC_CAN_FAULT_MOTOR_ERROR);
  }
}

static void on_frame(rtc_can *d, int b, const struct can_frame *f) {
  rtc_can_bus_error e;
  ++d->bus[b].st.rx;
  if (rtc_can_decode_error(f, &e)) {
    ++d->bus[b].st.err_frames;
    d->bus[b].st.err_classes |= e.classes;
    if (e.classes & CAN_ERR_CRTL) d->bus[b].last_ctrl = e.ctrl;
    d->faults |= e.faults;
    d->bus[b].faults |= e.faults;
    d->warns |= e.warns;
    return;
  }
  on_reply(d, b, f);
}

static void note_drops(rtc_can *d, rtc_can_bus *bus, uint32_t drops) {
  if (drops == bus->st.kernel_drops) return;
  bus->st.kernel_drops = drops;
  d->warns |= RTC_CAN_WARN_KERNEL_DROP;
}

/* Per-frame receive: up to RTC_CAN_RX_BUDGET frames. */
static void receive_bus_each(rtc_can *d, int b) {
  rtc_can_bus *bus = &d->bus[b];
  for (int k = 0; k < RTC_CAN_RX_BUDGET; ++k) {
    struct can_frame f;
    uint32_t drops = bus->st.kernel_drops;
    int r = d->ops->recv(d->ops_ctx, bus->fd, &f, &drops);
    note_drops(d, bus, drops);
    if (r == 0) return;
    if (r == -EMSGSIZE) { ++bus->st.rx; ++bus->st.rx_malformed; continue; }
    if (r < 0) { d->faults |= RTC_CAN_FAULT_RECV; bus->faults |= RTC_CAN_FAULT_RECV; return; }
    on_frame(d, b, &f);
  }
}

/* Batched receive: RTC_CAN_RX_BATCH frames per call, same budget. */
static void receive_bus_many(rtc_can *d, int b) {
  rtc_can_bus *bus = &d->bus[b];
  struct can_frame f[RTC_CAN_RX_BATCH];
  uint8_t bad[RTC_CAN_RX_BATCH];
  for (int got = 0; got < RTC_CAN_RX_BUDGET;) {
    uint32_t drops = bus->st.kernel_drops;
    int r = d->ops->recv_many(d->ops_ctx, bus->fd, f, bad, RTC_CAN_RX_BATCH, &drops);
    note_drops(d, bus, drops);
    if (r < 0) { d->faults |= RTC_CAN_FAULT_RECV; bus->faults |= RTC_CAN_FAULT_RECV; return; }
    if (r > RTC_CAN_RX_BATCH) r = RTC_CAN_RX_BATCH;
    for (int k = 0; k < r; ++k) {
      if (bad[k]) { ++bus->st.rx; ++bus->st.rx_malformed; }
      else on_frame(d, b, &f[k]);
    }
    got += r;
    if (r < RTC_CAN_RX_BATCH) return;
  }
}

static void receive_bus(rtc_can *d, int b) {
  if (d->ops->recv_many) receive_bus_many(d, b);
  else receive_bus_each(d, b);
}

static void supervise(rtc_can *d) {
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    rtc_can_motor *m = &d->motor[i];
    if (m->got_reply) m->miss = 0;
    else if (m->outstanding) ++m->miss;
    if (m->miss >= (uint32_t)d->cfg.miss_ticks && !(m->st.faults & RTC_CAN_MFAULT_NO_REPLY)) {
      latch_motor(d, i, RTC_CAN_MFAULT_NO_REPLY, RTC_CAN_FAULT_NO_REPLY);
    }
  }
}

static double at(const double *a, int i) { return a ? a[i] : 0.0; }

int rtc_can_motor_lost(const rtc_can *d, int i) {
  return (d->motor[i].st.faults & (RTC_CAN_MFAULT_NO_REPLY | RTC_CAN_MFAULT_MOTOR_ERROR)) ||
         d->bus[d->cfg.motor[i].bus].faults;
}

void rtc_can_safe_frame(const rtc_can *d, int i, uint8_t out[MITCAN_CMD_LEN]) {
  if (rtc_can_motor_lost(d, i)) {
    mitcan_pack_special(MITCAN_SPECIAL_EXIT, out);
    return;
  }
  const mitcan_cmd damp = {0.0, 0.0, 0.0, d->cfg.damp_kd, 0.0};
  (void)mitcan_pack_cmd(d->motor[i].range, &damp, out);
}

/* Packs every motor's frame: commands if no fault, else the safe state. A
 * non-finite input latches a fault, so then every motor gets the safe state. */
static void build_commands(rtc_can *d, const double *tau, const double *q,
                           const double *qd, const double *kp, const double *kd,
                           uint8_t out[][MITCAN_CMD_LEN]) {
  for (int i = 0; i < d->cfg.n_motors && !d->faults; ++i) {
    const mitcan_cmd c = {at(q, i), at(qd, i), at(kp, i), at(kd, i), at(tau, i)};
    unsigned fl = mitcan_pack_cmd(d->motor[i].range, &c, out[i]);
    if (fl & MITCAN_NONFINITE) {
      latch_motor(d, i, RTC_CAN_MFAULT_BAD_INPUT, RTC_CAN_FAULT_BAD_INPUT);
    } else if (fl) {
      d->warns |= RTC_CAN_WARN_CLAMPED;
    }
  }
  if (!d->faults) return;
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    rtc_can_safe_frame(d, i, out[i]);
    if (rtc_can_motor_lost(d, i)) d->motor[i].off_sent = 1;
  }
}

static void sent_ok(rtc_can *d, rtc_can_bus *bus, int i) {
  ++bus->st.tx;
  ++d->motor[i].st.tx_cmd;
  if (d->motor[i].outstanding++ == 0) d->motor[i].oldest_tick = d->tick;
}

static void sent_fail(rtc_can *d, rtc_can_bus *bus, int err) {
  ++bus->st.tx_fail;
  if (err == -EAGAIN || err == -ENOBUFS) d->warns |= RTC_CAN_WARN_TX_FULL;
  else {
    d->faults |= RTC_CAN_FAULT_SEND;
    bus->faults |= RTC_CAN_FAULT_SEND;
  }
}

/* Writes n frames of bus b (motors idx[]): one call per frame, or batches;
 * a failed frame is counted and the rest are still tried. */
static void send_bus(rtc_can *d, int b, const struct can_frame *f, const int *idx, int n) {
  rtc_can_bus *bus = &d->bus[b];
  for (int k = 0; k < n;) {
    int r;
    if (d->ops->send_many) {
      r = d->ops->send_many(d->ops_ctx, bus->fd, f + k, n - k);
    } else {
      r = d->ops->send(d->ops_ctx, bus->fd, f + k);
      r = r == 0 ? 1 : r;
    }
    if (r <= 0) {
      sent_fail(d, bus, r < 0 ? r : -EIO);
      ++k;
      continue;
    }
    if (r > n - k) r = n - k;
    for (int j = 0; j < r; ++j) sent_ok(d, bus, idx[k + j]);
    k += r;
  }
}

static void send_all(rtc_can *d, uint8_t data[][MITCAN_CMD_LEN]) {
  for (int b = 0; b < d->cfg.n_buses; ++b) {
    struct can_frame f[RTC_CAN_MAX_MOTORS];
    int idx[RTC_CAN_MAX_MOTORS], n = 0;
    for (int i = 0; i < d->cfg.n_motors; ++i) {
      if (d->cfg.motor[i].bus != b) continue;
      memset(&f[n], 0, sizeof f[n]);
      f[n].can_id = d->cfg.motor[i].id;
      f[n].can_dlc = MITCAN_CMD_LEN;
      memcpy(f[n].data, data[i], MITCAN_CMD_LEN);
      idx[n++] = i;
    }
    if (n) send_bus(d, b, f, idx, n);
  }
}

static void fill_meas(const rtc_can *d, rtc_can_meas *meas) {
  for (int i = 0; meas && i < d->cfg.n_motors; ++i) {
    const rtc_can_motor *m = &d->motor[i];
    rtc_can_meas *o = &meas[i];
    o->q = m->last.p;
    o->qd = m->last.v;
    o->tau = m->last.t;
    o->current = m->last.current;
    o->vbus = m->last.vbus;
    o->temp_c = m->last.temp_c;
    o->error = m->last.error;
    o->fresh = m->got_reply;
    o->valid = m->st.rx_reply > 0;
    o->age = o->valid ? (uint32_t)(d->tick - m->st.last_reply_tick) : UINT32_MAX;
    o->faults = m->st.faults;
  }
}

/* Sends the special frame of the pending request and updates the mode. */
static void send_sequence(rtc_can *d, uint8_t data[][MITCAN_CMD_LEN]) {
  mitcan_special s = d->pending == RTC_CAN_REQ_ENABLE    ? MITCAN_SPECIAL_ENTER
                     : d->pending == RTC_CAN_REQ_DISABLE ? MITCAN_SPECIAL_EXIT
                                                         : MITCAN_SPECIAL_ZERO;
  for (int i = 0; i < d->cfg.n_motors; ++i) mitcan_pack_special(s, data[i]);
  send_all(d, data);
  if (d->pending == RTC_CAN_REQ_ENABLE) d->mode = RTC_CAN_ENABLED;
  if (d->pending == RTC_CAN_REQ_DISABLE) d->mode = RTC_CAN_DISABLED;
  d->pending = RTC_CAN_REQ_NONE;
}

uint32_t rtc_can_tick(rtc_can *d, const double *tau, const double *q_des,
                      const double *qd_des, const double *kp, const double *kd,
                      rtc_can_meas *meas) {
  uint8_t data[RTC_CAN_MAX_MOTORS][MITCAN_CMD_LEN];
  ++d->tick;
  for (int b = 0; b < d->cfg.n_buses; ++b) receive_bus(d, b);
  supervise(d);
  if (d->pending != RTC_CAN_REQ_NONE) {
    send_sequence(d, data);
  } else if (d->mode == RTC_CAN_ENABLED) {
    build_commands(d, tau, q_des, qd_des, kp, kd, data);
    send_all(d, data);
  }
  fill_meas(d, meas);
  for (int i = 0; i < d->cfg.n_motors; ++i) d->motor[i].got_reply = 0;
  return d->faults;
}

int rtc_can_receive(rtc_can *d) {
  for (int b = 0; b < d->cfg.n_buses; ++b) receive_bus(d, b);
  int waiting = 0;
  for (int i = 0; i < d->cfg.n_motors; ++i) waiting += d->motor[i].outstanding > 0;
  return waiting;
}

int rtc_can_fd(const rtc_can *d, int b) {
  return (b >= 0 && b < d->cfg.n_buses) ? d->bus[b].fd : -1;
}

void rtc_can_reset_faults(rtc_can *d) {
  int reenable = 0;
  d->faults = 0;
  d->warns = 0;
  for (int b = 0; b < d->cfg.n_buses; ++b) d->bus[b].faults = 0;
  for (int i = 0; i < d->cfg.n_motors; ++i) {
    reenable |= d->motor[i].off_sent;
    d->motor[i].off_sent = 0;
    d->motor[i].st.faults = 0;
    d->motor[i].miss = 0;
    d->motor[i].outstanding = 0;
  }
  if (reenable && d->mode == RTC_CAN_ENABLED && d->pending == RTC_CAN_REQ_NONE)
    d->pending = RTC_CAN_REQ_ENABLE;
}

uint64_t rtc_can_outstanding(const rtc_can *d) {
  uint64_t s = 0;
  for (int i = 0; i < d->cfg.n_motors; ++i) s += d->motor[i].outstanding;
  return s;
}
