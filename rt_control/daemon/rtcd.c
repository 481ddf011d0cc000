/* rt_control daemon core: see rtcd.h. */
#define _GNU_SOURCE
#include "rtcd.h"

#include "lcm_local.h"
#include "rtc_gaitlib.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

int64_t rtcd_now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000LL + t.tv_nsec;
}

void rtcd_hist_add(rtcd_hist *h, int64_t ns) {
  int64_t us = ns / 1000;
  int b = 0;
  while (b < RTCD_HIST_BINS - 1 && us >= (1LL << b)) ++b;
  h->bins[b]++;
  h->n++;
  if (ns > h->max_ns) h->max_ns = ns;
}

int64_t rtcd_hist_percentile(const rtcd_hist *h, double p) {
  int64_t want = (int64_t)(p * (double)h->n + 0.5), acc = 0;
  for (int b = 0; b < RTCD_HIST_BINS; ++b) {
    acc += h->bins[b];
    if (acc >= want && acc > 0) return (1LL << b) * 1000;
  }
  return h->max_ns;
}

/* --- Receive: every message is validated (rtcd_check.h) before it can change what the
 * robot does; a rejected one is dropped and counted by kind. --- */

static void on_state(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  rtcd *d = (rtcd *)u;
  cosmos_robot_state_t m;
  const int size = rb->data_size > 1u << 20 ? -1 : (int)rb->data_size;
  const int v = rtcd_check_state(&d->sref, rb->data, size, &m);
  d->rej_state[v]++;
  if (v == RTCD_RX_DECODE) d->rx_dropped++;
  if (v == RTCD_RX_REPEAT) { /* lockstep re-send of the same state */
    d->rx_state++;
    d->rx_repeats++;
    /* Lockstep: the simulator resends while it waits, so our answer to this seq was lost
     * (CONVENTIONS: answer a repeated seq again with the same command). */
    if (d->cfg.lockstep && d->ticked_seq == m.seq) d->resend_cmd = 1;
    return;
  }
  if (v != RTCD_RX_OK) {
    /* Held: the last good sample stays in use. A run of bad samples each claiming a newer
     * seq is a sensor that went bad, not a stray datagram: it latches a fault, and (lockstep)
     * the seq is answered on damping so the run goes on. */
    if ((v == RTCD_RX_NONFINITE || v == RTCD_RX_IMPLAUSIBLE) && m.seq > d->sref.seq &&
        ++d->bad_run >= RTCD_BAD_SENSOR_N) {
      d->daemon_faults |= RTCD_FAULT_BAD_SENSOR;
      if (d->have_state && m.seq != d->last_seq) {
        d->state.seq = m.seq;
        d->state.utime = m.utime;
        d->last_seq = m.seq;
        d->new_state = 1;
      }
    }
    return;
  }
  d->rx_state++;
  d->bad_run = 0;
  rtcd_state_ref_accept(&d->sref, &m, rb->data, size);
  d->state = m;
  d->last_seq = m.seq;
  d->have_state = 1;
  d->new_state = 1;
  d->state_rx_us = rtcd_now_ns() / 1000;
  /* recv_utime is LCM's receive stamp on the wall clock: its age moves it to ours. */
  struct timespec wall;
  clock_gettime(CLOCK_REALTIME, &wall);
  int64_t age_us = (int64_t)wall.tv_sec * 1000000LL + wall.tv_nsec / 1000 - rb->recv_utime;
  if (age_us < 0 || age_us > 1000000) age_us = 0; /* a clock step: take the handling time */
  d->state_arrival_ns = d->state_rx_us * 1000 - age_us * 1000;
}

static void on_request(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  rtcd *d = (rtcd *)u;
  cosmos_control_request_t m;
  memset(&m, 0, sizeof m);
  const int size = rb->data_size > 1u << 20 ? -1 : (int)rb->data_size;
  const int v = rtcd_check_request(d->req_utime, rb->data, size, &m);
  d->rej_req[v]++;
  if (v == RTCD_RX_DECODE) d->rx_dropped++;
  if (v != RTCD_RX_OK) return; /* MODE_RESET over LCM lands here: reset is local only */
  d->rx_req++;
  if (m.utime > d->req_utime) d->req_utime = m.utime;
  d->await_request = 0;
  d->req.mode = m.mode;
  d->req.v_target = m.v_target;
  d->req.y_target = m.y_target;
}

static void on_gt(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  rtcd *d = (rtcd *)u;
  cosmos_sim_ground_truth_t m;
  const int size = rb->data_size > 1u << 20 ? -1 : (int)rb->data_size;
  const int v = rtcd_check_gt(d->rx_gt ? d->gt.seq : -1, rb->data, size, &m);
  d->rej_gt[v]++;
  if (v == RTCD_RX_DECODE) d->rx_dropped++;
  if (v != RTCD_RX_OK) return;
  d->gt = m;
  d->rx_gt++;
}

/* LCM's UDP receiver takes a buffer per datagram from a free list and mallocs a new one
 * when the list is empty, so the first burst of N pending datagrams allocates N buffers.
 * Grow that pool at init with a burst to ourselves, so the loop only reuses buffers. */
static void on_prime(const lcm_recv_buf_t *rb, const char *ch, void *u) { ++*(int *)u; }

static int prime_receive_pool(rtcd *d, char *err, int errlen) {
  char ch[80];
  snprintf(ch, sizeof ch, "%sRTCD_PRIME", d->cfg.prefix);
  static int got;
  got = 0;
  lcm_subscription_t *s = lcm_subscribe(d->lcm, ch, on_prime, &got);
  if (!s) {
    snprintf(err, (size_t)errlen, "LCM subscribe failed");
    return -1;
  }
  lcm_subscription_set_queue_capacity(s, RTCD_PRIME_BURST);
  for (int i = 0; i < RTCD_PRIME_BURST; ++i) lcm_publish(d->lcm, ch, d->tel_buf, sizeof d->tel_buf / 2);
  const struct timespec pause = {0, 100000000L}; /* let the receiver queue all of them */
  nanosleep(&pause, NULL);
  const int64_t until = rtcd_now_ns() + 500000000LL;
  while (got < RTCD_PRIME_BURST && rtcd_now_ns() < until) lcm_handle_timeout(d->lcm, 20);
  lcm_unsubscribe(d->lcm, s);
  return 0;
}

int rtcd_init(rtcd *d, const rtcd_config *cfg, char *err, int errlen) {
  memset(d, 0, sizeof *d);
  d->cfg = *cfg;
  rtc_params p;
  rtc_params_default(&p);
  p.stale_us = cfg->stale_us;
  p.dt = 1e-9 * (double)cfg->period_ns;
  if (rtc_init(&d->ctl, rtc_robot(), rtc_gaitlib_default(), &p) != 0) {
    snprintf(err, (size_t)errlen, "controller init failed");
    return -1;
  }
  d->req.mode = cfg->initial_mode;
  d->req.v_target = cfg->initial_v;
  if (rtc_velest_init(&d->est, rtc_robot()) != 0) {
    snprintf(err, (size_t)errlen, "estimator init failed");
    return -1;
  }
  snprintf(d->ch_state, sizeof d->ch_state, "%sSTATE", cfg->prefix);
  snprintf(d->ch_cmd, sizeof d->ch_cmd, "%sCMD", cfg->prefix);
  snprintf(d->ch_req, sizeof d->ch_req, "%sREQUEST", cfg->prefix);
  snprintf(d->ch_tel, sizeof d->ch_tel, "%sTELEMETRY", cfg->prefix);
  snprintf(d->ch_gt, sizeof d->ch_gt, "%sGROUND_TRUTH", cfg->prefix);
  const int filtered = !strncmp(cfg->lcm_url, "udpm", 4) && !cfg->lcm_any_source;
  if (filtered) lcm_local_arm(); /* filtered before bound */
  d->lcm = lcm_create(cfg->lcm_url);
  if (!d->lcm) {
    snprintf(err, (size_t)errlen, "cannot open LCM at '%s'", cfg->lcm_url);
    return -1;
  }
  lcm_subscription_t *s1 = lcm_subscribe(d->lcm, d->ch_state, on_state, d);
  lcm_subscription_t *s2 = lcm_subscribe(d->lcm, d->ch_req, on_request, d);
  if (!s1 || !s2) {
    snprintf(err, (size_t)errlen, "LCM subscribe failed");
    return -1;
  }
  lcm_subscription_set_queue_capacity(s1, 4);
  if (cfg->velocity_source == RTCD_VEL_GROUND_TRUTH &&
      !lcm_subscribe(d->lcm, d->ch_gt, on_gt, d)) {
    snprintf(err, (size_t)errlen, "LCM subscribe failed");
    return -1;
  }
  d->last_seq = -1;
  d->ticked_seq = -1;
  rtcd_state_ref_init(&d->sref, cfg->period_ns / 1000);
  d->req_utime = INT64_MIN;
  /* Only this host talks to the controller: a source-address filter on LCM's sockets
   * (lcm_local.h). Other providers (memq://) have no network. */
  if (filtered && lcm_local_lock(2, err, errlen) < 0) return -1;
  if (prime_receive_pool(d, err, errlen) != 0) return -1;
  /* Lockstep: the motors' peer (sim_bridge) answers after stepping, so wait for it. */
  snprintf(d->ch_mot, sizeof d->ch_mot, "%sMOTOR_STATUS", cfg->prefix);
  if (rtcd_motors_init(&d->mot, cfg->motor_backend, cfg->can,
                       cfg->can_ops ? cfg->can_ops : &rtc_can_socketcan_ops, cfg->can_ctx,
                       cfg->lockstep ? 500 : 0, err, errlen) != 0)
    return -1;
  /* CAN safe state: the motors that still answer get the controller's own damping gain. */
  d->mot.drv.cfg.damp_kd = d->ctl.p.kd_damp;
  return 0;
}

void rtcd_destroy(rtcd *d) {
  rtcd_motors_close(&d->mot);
  if (d->lcm) lcm_destroy(d->lcm);
  d->lcm = NULL;
}

int rtcd_poll(rtcd *d, int timeout_ms) {
  int n = 0, r = lcm_handle_timeout(d->lcm, timeout_ms);
  while (r > 0) {
    ++n;
    r = lcm_handle_timeout(d->lcm, 0);
  }
  if (r < 0 && errno == EINTR) return n; /* a signal (SIGINT, SIGTERM) woke the wait */
  return r < 0 ? -1 : n;
}

/* --- Tick --- */

static void fill_sensors(rtcd *d) {
  const cosmos_robot_state_t *m = &d->state;
  rtc_sensors *s = &d->sens;
  /* Real time: the age is wall time since arrival. Lockstep: the simulator waits for us,
   * so the sample is as old as its simulated time says (the core sees zero age). */
  s->t_us = d->cfg.lockstep ? m->utime : d->state_rx_us;
  memcpy(s->q, m->q, sizeof s->q);
  memcpy(s->qd, m->qd, sizeof s->qd);
  memcpy(s->tau, m->tau, sizeof s->tau);
  rtcd_motors_read(&d->mot, s); /* CAN: joint q, qd, tau from the motors' replies */
  memcpy(s->imu_quat, m->imu_quat, sizeof s->imu_quat);
  memcpy(s->imu_gyro, m->imu_gyro, sizeof s->imu_gyro);
  memcpy(s->imu_accel, m->imu_accel, sizeof s->imu_accel);
  memcpy(s->ankle_force, m->ankle_force, sizeof s->ankle_force);
  memcpy(s->ankle_torque, m->ankle_torque, sizeof s->ankle_torque);
  if (d->cfg.velocity_source == RTCD_VEL_GROUND_TRUTH) {
    memcpy(s->v_world, d->gt.base_linvel, sizeof s->v_world);
  } else if (d->cfg.velocity_source == RTCD_VEL_ESTIMATOR && d->new_state) {
    /* Once per new packet, timed by the packet's own clock (arrival jitter is not dt).
     * A non-finite input gives NaN, which the controller turns into a safe fault. */
    rtc_velest_step(&d->est, s, m->utime, s->v_world);
  } else if (d->cfg.velocity_source == RTCD_VEL_ZERO) {
    s->v_world[0] = s->v_world[1] = s->v_world[2] = 0;
  }
}

static void publish_cmd(rtcd *d) {
  if (d->mot.backend != RTCD_MOTORS_LCM) return; /* CAN: the motors got it */
  cosmos_joint_cmd_t c;
  c.utime = d->state.utime;
  c.seq = d->state.seq;
  memcpy(c.tau_ff, d->out.tau_ff, sizeof c.tau_ff);
  memcpy(c.q_des, d->out.q_des, sizeof c.q_des);
  memcpy(c.qd_des, d->out.qd_des, sizeof c.qd_des);
  memcpy(c.kp, d->out.kp, sizeof c.kp);
  memcpy(c.kd, d->out.kd, sizeof c.kd);
  int n = cosmos_joint_cmd_t_encode(d->cmd_buf, 0, (int)sizeof d->cmd_buf, &c);
  if (n > 0) lcm_publish(d->lcm, d->ch_cmd, d->cmd_buf, (unsigned)n);
}

static void publish_telemetry(rtcd *d) {
  cosmos_controller_telemetry_t t;
  memset(&t, 0, sizeof t);
  t.utime = d->state.utime;
  t.seq = d->state.seq;
  t.mode = (int8_t)d->out.mode;
  t.faults = (int32_t)(d->out.faults | d->daemon_faults);
  t.stance = (int8_t)d->out.stance;
  t.phase = d->out.phase;
  t.step_time = d->out.step_time;
  t.v_target = d->req.v_target;
  memcpy(t.v_est, d->sens.v_world, sizeof t.v_est);
  memcpy(t.v_baseline, d->est.v_baseline, sizeof t.v_baseline); /* 0 unless estimator mode */
  t.contact[0] = (int8_t)d->out.contact[0];
  t.contact[1] = (int8_t)d->out.contact[1];
  memcpy(t.q_des, d->out.q_des, sizeof t.q_des);
  memcpy(t.qd_des, d->out.qd_des, sizeof t.qd_des);
  memcpy(t.tau_out, d->out.tau_ff, sizeof t.tau_out);
  t.ticks = d->ticks;
  t.deadline_misses = d->deadline_misses;
  t.rx_dropped = d->rx_dropped;
  t.state_nonfinite = d->rej_state[RTCD_RX_NONFINITE];
  t.state_implausible = d->rej_state[RTCD_RX_IMPLAUSIBLE];
  t.state_old = d->rej_state[RTCD_RX_OLD];
  t.state_jump = d->rej_state[RTCD_RX_JUMP];
  t.state_conflict = d->rej_state[RTCD_RX_CONFLICT];
  t.request_reset_dropped = d->rej_req[RTCD_RX_RESET];
  t.request_rejected = d->rej_req[RTCD_RX_NONFINITE] + d->rej_req[RTCD_RX_IMPLAUSIBLE] +
                       d->rej_req[RTCD_RX_OLD];
  t.local_resets = d->local_resets;
  t.compute_ns = d->last_compute_ns;
  t.wake_latency_ns = d->last_latency_ns;
  memcpy(t.compute_hist, d->compute.bins, sizeof t.compute_hist);
  memcpy(t.latency_hist, d->latency.bins, sizeof t.latency_hist);
  int n = cosmos_controller_telemetry_t_encode(d->tel_buf, 0, (int)sizeof d->tel_buf, &t);
  if (n > 0) lcm_publish(d->lcm, d->ch_tel, d->tel_buf, (unsigned)n);
}

static void publish_motor_status(rtcd *d) {
  if (d->mot.backend != RTCD_MOTORS_CAN) return;
  cosmos_motor_status_t st;
  rtcd_motors_status(&d->mot, d->state.utime, &st);
  int n = cosmos_motor_status_t_encode(d->mot_buf, 0, (int)sizeof d->mot_buf, &st);
  if (n > 0) lcm_publish(d->lcm, d->ch_mot, d->mot_buf, (unsigned)n);
}

void rtcd_tick(rtcd *d, int64_t wake_latency_ns) {
  const int64_t t0 = rtcd_now_ns();
  int motors_ready = 0;
  if (d->cfg.local_reset && *d->cfg.local_reset) { /* the deliberate local act */
    *d->cfg.local_reset = 0;
    d->req.mode = RTC_MODE_RESET;
    d->daemon_faults = 0;
    d->bad_run = 0;
    d->local_resets++;
  }
  /* A latched daemon fault holds the core in e-stop (ESTOP latches there too). */
  if (d->daemon_faults && d->req.mode != RTC_MODE_RESET) d->req.mode = RTC_MODE_ESTOP;
  if (d->have_state) {
    fill_sensors(d);
    motors_ready = rtcd_motors_ready(&d->mot);
    const int64_t now_us = d->cfg.lockstep ? d->state.utime : t0 / 1000;
    if (d->cfg.profile) rtcd_profile_apply(d->cfg.profile, d->state.sim_time, &d->req);
    /* CAN: until every motor has answered once its q is unknown, so no control. */
    const rtc_side prev_stance = d->out.stance;
    if (motors_ready) rtc_step(&d->ctl, &d->req, &d->sens, now_us, &d->out);
    else d->out.mode = RTC_MODE_IDLE;
    if (d->out.mode == RTC_MODE_WALK && d->out.stance != prev_stance) d->stance_switches++;
    rtcd_motors_write(&d->mot, &d->out, motors_ready); /* CAN: send; fault -> zero torque */
  } else {
    /* No sensor packet yet (robot or simulator not up): nothing to control, and not a
     * fault to latch; nothing is sent either (no seq to answer). */
    d->out.mode = RTC_MODE_IDLE;
  }
  if (d->req.mode == RTC_MODE_RESET) { /* reset is one-shot; it also clears CAN faults */
    /* Never restarts motion by itself: idle until a new REQUEST (and the profile's
     * stand -> walk switch only acts on STAND). */
    d->req.mode = RTC_MODE_IDLE;
    d->req.v_target = 0;
    d->await_request = 1;
    if (d->mot.backend == RTCD_MOTORS_CAN) rtc_can_reset_faults(&d->mot.drv);
  }
  const int64_t t1 = rtcd_now_ns();
  d->last_compute_ns = (int32_t)(t1 - t0);
  d->last_latency_ns = (int32_t)wake_latency_ns;
  rtcd_hist_add(&d->compute, t1 - t0);
  d->ticks++;
  d->ticked_seq = d->state.seq;
  d->new_state = 0;
  if (d->have_state) publish_cmd(d);
  if (d->cfg.telemetry_every > 0 && d->ticks % d->cfg.telemetry_every == 0) {
    publish_telemetry(d);
    publish_motor_status(d);
  }
}

void rtcd_send_damping(rtcd *d, int n) {
  for (int j = 0; j < RTC_NJ; ++j) {
    d->out.tau_ff[j] = 0;
    d->out.kp[j] = 0;
    d->out.kd[j] = d->ctl.p.kd_damp;
    d->out.qd_des[j] = 0;
  }
  for (int i = 0; i < n; ++i) publish_cmd(d);
}

/* --- Loops --- */

static void ts_add_ns(struct timespec *t, int64_t ns) {
  t->tv_nsec += ns;
  while (t->tv_nsec >= 1000000000L) {
    t->tv_nsec -= 1000000000L;
    t->tv_sec++;
  }
  while (t->tv_nsec < 0) {
    t->tv_nsec += 1000000000L;
    t->tv_sec--;
  }
}

int64_t rtcd_phase_adjust(int fresh, int64_t age_ns, int64_t period_ns) {
  const int64_t step = period_ns / 20, target = period_ns / 4;
  /* No new STATE yet: it comes after our tick, so tick a little later. */
  if (!fresh) return step / 5;
  int64_t e = age_ns - target; /* > 0: ticking too long after the arrival */
  if (e > period_ns / 2) e -= period_ns; /* nearer the next STATE's arrival: go later */
  int64_t adj = -e / 4;
  return adj > step ? step : adj < -step ? -step : adj;
}

int rtcd_run_realtime(rtcd *d, volatile sig_atomic_t *stop, int64_t max_ticks) {
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  while (!*stop && (max_ticks <= 0 || d->ticks < max_ticks)) {
    ts_add_ns(&next, d->cfg.period_ns);
    int r;
    do r = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
    while (r == EINTR && !*stop);
    const int64_t deadline = (int64_t)next.tv_sec * 1000000000LL + next.tv_nsec;
    const int64_t lat = rtcd_now_ns() - deadline;
    if (d->latency_samples && d->latency.n < d->latency_cap)
      d->latency_samples[d->latency.n] = (int32_t)lat;
    rtcd_hist_add(&d->latency, lat);
    if (rtcd_poll(d, 0) < 0) return -1;
    const int fresh = d->new_state;
    const int64_t age = rtcd_now_ns() - d->state_arrival_ns;
    rtcd_tick(d, lat);
    if (d->have_state) { /* follow the STATE's clock (rtcd_phase_adjust) */
      const int64_t adj = rtcd_phase_adjust(fresh, age, d->cfg.period_ns);
      ts_add_ns(&next, adj);
      d->phase_shift_ns += adj;
    }
    const int64_t now = rtcd_now_ns();
    if (now > deadline + d->cfg.period_ns) {
      d->deadline_misses++;
      /* Skip the periods we lost instead of bursting to catch up, but stay on the
       * original grid (a reset to "now" would drift the phase by each miss's lateness). */
      const int64_t lost = (now - deadline) / d->cfg.period_ns; /* >= 1; next tick: first grid point after now */
      ts_add_ns(&next, lost * d->cfg.period_ns);
    }
    /* Sensors lost (after the first STATE): the controller damps after stale_us; after
     * sensor_loss_exit_us the loop ends by itself. */
    if (d->cfg.sensor_loss_exit_us > 0 && d->have_state &&
        now / 1000 - d->state_rx_us > d->cfg.sensor_loss_exit_us)
      return RTCD_RUN_SENSOR_LOSS;
  }
  return 0;
}

int rtcd_run_lockstep(rtcd *d, volatile sig_atomic_t *stop, int64_t max_ticks, int timeout_ms) {
  int64_t last_rx = rtcd_now_ns();
  while (!*stop && (max_ticks <= 0 || d->ticks < max_ticks)) {
    if (rtcd_poll(d, 10) < 0) return -1;
    if (d->resend_cmd && !d->new_state) {
      d->cmd_resends++;
      publish_cmd(d); /* same state and output as the last tick: the same bytes */
    }
    d->resend_cmd = 0;
    if (d->new_state) {
      rtcd_tick(d, 0);
      last_rx = rtcd_now_ns();
    } else if (timeout_ms > 0 && rtcd_now_ns() - last_rx > (int64_t)timeout_ms * 1000000LL) {
      return RTCD_RUN_TIMEOUT;
    }
  }
  return 0;
}
