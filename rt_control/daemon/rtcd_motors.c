/* rt_control daemon motor backend: see rtcd_motors.h. */
#define _GNU_SOURCE
#include "rtcd_motors.h"

#include <linux/can/error.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

int rtcd_motors_parse_backend(const char *s) {
  if (!strcmp(s, "lcm")) return RTCD_MOTORS_LCM;
  if (!strcmp(s, "can")) return RTCD_MOTORS_CAN;
  return -1;
}

/* Splits "a,b,c" into cfg->bus[].ifname. */
static int parse_ifs(const char *list, rtc_can_cfg *cfg, char *err, int errlen) {
  const char *p = list;
  cfg->n_buses = 0;
  for (;;) {
    const char *e = strchr(p, ',');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    if (len == 0 || len >= RTC_CAN_IFNAMSIZ) {
      snprintf(err, (size_t)errlen, "--can-if '%s': interface names must be 1..%d characters",
               list, RTC_CAN_IFNAMSIZ - 1);
      return -1;
    }
    if (cfg->n_buses == RTC_CAN_MAX_BUSES) {
      snprintf(err, (size_t)errlen, "--can-if '%s': more than %d interfaces", list,
               RTC_CAN_MAX_BUSES);
      return -1;
    }
    rtc_can_bus_cfg *b = &cfg->bus[cfg->n_buses++];
    memcpy(b->ifname, p, len);
    b->ifname[len] = 0;
    b->bitrate = RTCD_CAN_BITRATE;
    if (!e) return 0;
    p = e + 1;
  }
}

int rtcd_motors_table(const char *if_list, double rate_hz, rtc_can_cfg *cfg, char *err, int errlen) {
  rtc_can_cfg_default(cfg);
  cfg->rate_hz = rate_hz;
  if (parse_ifs(if_list, cfg, err, errlen) != 0) return -1;
  /* Even spread, the first buses take the remainder: joints of one leg stay together
   * as far as the count allows. */
  const int nb = cfg->n_buses, base = RTC_NJ / nb, extra = RTC_NJ % nb;
  int j = 0;
  for (int b = 0; b < nb; ++b)
    for (int k = 0; k < base + (b < extra); ++k, ++j)
      cfg->motor[j] = (rtc_can_motor_cfg){.bus = (uint8_t)b, .id = (uint16_t)(j + 1),
                                          .type = MITCAN_COSMOS, .reply_len = 0};
  cfg->n_motors = RTC_NJ;
  return 0;
}

int rtcd_motors_init(rtcd_motors *m, int backend, const rtc_can_cfg *cfg, const rtc_can_ops *ops,
                     void *ctx, int wait_ms, char *err, int errlen) {
  memset(m, 0, sizeof *m);
  m->backend = backend;
  m->wait_ms = wait_ms;
  if (backend == RTCD_MOTORS_LCM) return 0;
  if (backend != RTCD_MOTORS_CAN || !cfg || !ops || cfg->n_motors != RTC_NJ) {
    snprintf(err, (size_t)errlen, "CAN motors: need a table of %d motors", RTC_NJ);
    return -1;
  }
  if (rtc_can_init(&m->drv, cfg, ops, ctx, err, (size_t)errlen) != RTC_CAN_OK) return -1;
  rtc_can_request_seq(&m->drv, RTC_CAN_REQ_ENABLE);
  return 0;
}

int rtcd_motors_ready(const rtcd_motors *m) {
  if (m->backend != RTCD_MOTORS_CAN) return 1;
  for (int i = 0; i < RTC_NJ; ++i)
    if (m->drv.motor[i].st.rx_reply == 0) return 0;
  return 1;
}

static int64_t now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

/* Lockstep: the peer answers after it has stepped, so wait for every reply owed. */
static void drain(rtcd_motors *m) {
  int owed = rtc_can_receive(&m->drv);
  if (owed == 0 || m->wait_ms <= 0) return;
  struct pollfd fds[RTC_CAN_MAX_BUSES];
  const int nb = m->drv.cfg.n_buses;
  for (int b = 0; b < nb; ++b) fds[b] = (struct pollfd){rtc_can_fd(&m->drv, b), POLLIN, 0};
  const int64_t until = now_ms() + m->wait_ms;
  for (int64_t left = m->wait_ms; owed > 0 && left > 0; left = until - now_ms()) {
    if (poll(fds, (nfds_t)nb, (int)left) <= 0) break;
    owed = rtc_can_receive(&m->drv);
  }
}

void rtcd_motors_read(rtcd_motors *m, rtc_sensors *s) {
  if (m->backend != RTCD_MOTORS_CAN) return;
  drain(m);
  for (int i = 0; i < RTC_NJ; ++i) {
    const rtc_can_motor *mo = &m->drv.motor[i];
    const int seen = mo->st.rx_reply > 0;
    s->q[i] = seen ? mo->last.p : 0;
    s->qd[i] = seen ? mo->last.v : 0;
    s->tau[i] = seen ? mo->last.t : 0;
  }
}

/* What the motors got: the safe state's damping, or zero (commanded off; or no fault
 * but not ready: zero torque). */
static void mirror_output(const rtc_can *drv, uint32_t faults, rtc_output *out) {
  for (int j = 0; j < RTC_NJ; ++j) {
    out->tau_ff[j] = out->kp[j] = out->qd_des[j] = 0;
    out->kd[j] = faults && !rtc_can_motor_lost(drv, j) ? drv->cfg.damp_kd : 0;
  }
}

uint32_t rtcd_motors_write(rtcd_motors *m, rtc_output *out, int ready) {
  if (m->backend != RTCD_MOTORS_CAN) return 0;
  static const double zeros[RTC_NJ];
  if (ready)
    m->faults = rtc_can_tick(&m->drv, out->tau_ff, out->q_des, out->qd_des, out->kp, out->kd, m->meas);
  else
    m->faults = rtc_can_tick(&m->drv, zeros, NULL, NULL, NULL, NULL, m->meas);
  if (m->faults || !ready) {
    mirror_output(&m->drv, m->faults, out);
    m->zero_ticks++;
  }
  return m->faults;
}

static int32_t bus_state(const rtc_can_bus *b) {
  if (b->st.err_classes & CAN_ERR_BUSOFF) return 3;
  if (b->last_ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) return 2;
  if (b->last_ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) return 1;
  return 0;
}

void rtcd_motors_status(const rtcd_motors *m, int64_t utime, cosmos_motor_status_t *st) {
  memset(st, 0, sizeof *st);
  st->utime = utime;
  if (m->backend != RTCD_MOTORS_CAN) return;
  for (int i = 0; i < RTC_NJ; ++i) {
    const rtc_can_meas *me = &m->meas[i];
    st->enabled[i] = (int8_t)(m->drv.mode == RTC_CAN_ENABLED);
    st->fault[i] = (int32_t)(me->faults | (m->faults << 8));
    st->position[i] = me->q;
    st->velocity[i] = me->qd;
    st->torque[i] = me->tau;
    st->temperature[i] = me->temp_c;
  }
  const int nb = m->drv.cfg.n_buses < 4 ? m->drv.cfg.n_buses : 4; /* message holds 4 */
  st->n_buses = (int8_t)nb;
  for (int b = 0; b < nb; ++b) {
    const rtc_can_bus *bu = &m->drv.bus[b];
    st->bus_tx[b] = (int64_t)bu->st.tx;
    st->bus_rx[b] = (int64_t)bu->st.rx;
    st->bus_drops[b] = bu->st.kernel_drops;
    st->bus_errors[b] = (int64_t)bu->st.err_frames;
    st->bus_state[b] = bus_state(bu);
  }
}

void rtcd_motors_close(rtcd_motors *m) {
  if (m->backend != RTCD_MOTORS_CAN || !m->drv.open) return;
  static const double zeros[RTC_NJ];
  if (rtc_can_request_seq(&m->drv, RTC_CAN_REQ_DISABLE) == RTC_CAN_OK)
    rtc_can_tick(&m->drv, zeros, NULL, NULL, NULL, NULL, m->meas);
  rtc_can_close(&m->drv);
}
