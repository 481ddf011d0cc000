/* mit_motor_emu's motor logic: see mit_emu_model.h. */
#include "mit_emu_model.h"

#include <math.h>
#include <string.h>

void mit_emu_motor_init(mit_emu_motor *m, double t) {
  memset(m, 0, sizeof *m);
  m->last_t = t;
  m->last_rx_t = t;
}

int mit_emu_watchdog(const mit_emu_params *p, mit_emu_motor *m, double t) {
  if (!m->enabled || p->watchdog_s <= 0 || t - m->last_rx_t <= p->watchdog_s) return 0;
  m->enabled = 0;
  memset(&m->cmd, 0, sizeof m->cmd);
  ++m->watchdog_trips;
  return 1;
}

static void step_model(const mit_emu_params *p, mit_emu_motor *m, double dt) {
  const mitcan_range *r = p->r;
  double tau = 0.0;
  if (m->enabled) tau = m->cmd.kp * (m->cmd.p - m->q) + m->cmd.kd * (m->cmd.v - m->qd) + m->cmd.t;
  tau = fmin(fmax(tau, r->t_min), r->t_max);
  m->qd += dt * (tau - p->damping * m->qd) / p->inertia;
  m->qd = fmin(fmax(m->qd, r->v_min), r->v_max);
  m->q = fmin(fmax(m->q + dt * m->qd, r->p_min), r->p_max);
  m->tau = tau;
}

int mit_emu_frame(const mit_emu_params *p, mit_emu_motor *m, const uint8_t *data, size_t len,
                  double t) {
  if (len != MITCAN_CMD_LEN) return 0; /* firmware: commands only */
  mit_emu_watchdog(p, m, t);           /* the gap before this frame */
  step_model(p, m, fmin(fmax(t - m->last_t, 0.0), 0.01));
  m->last_t = t;
  m->last_rx_t = t;
  const mitcan_special s = mitcan_special_kind(data, len);
  if (s == MITCAN_SPECIAL_ENTER) m->enabled = 1;
  else if (s == MITCAN_SPECIAL_EXIT) { m->enabled = 0; memset(&m->cmd, 0, sizeof m->cmd); }
  else if (s == MITCAN_SPECIAL_ZERO) m->q = 0.0;
  else if (m->enabled) (void)mitcan_unpack_cmd(p->r, data, len, &m->cmd);
  if (!m->enabled) m->tau = 0.0; /* out of motor mode: no torque, and it says so */
  return 1;
}

int mit_emu_reply(const mit_emu_params *p, const mit_emu_motor *m, int id, int reply_len,
                  uint8_t out[8]) {
  mitcan_reply rep;
  memset(&rep, 0, sizeof rep);
  rep.id = (uint8_t)id;
  rep.len = (uint8_t)reply_len;
  rep.p = m->q;
  rep.v = m->qd;
  rep.t = m->tau;
  rep.vbus = 48.0;
  rep.temp_c = 30;
  return (int)mitcan_pack_reply(p->r, &rep, out);
}
