/* rt_control daemon core: LCM I/O around rtc_core, the fixed-rate and lockstep loops,
 * timing histograms. A library so tests can drive the very loop the daemon runs.
 * Everything after rtcd_init() is allocation-free: messages are fixed-size, decoded into
 * the struct, encoded into static buffers and sent with raw lcm_publish(). */
#ifndef RTCD_H
#define RTCD_H
#include <lcm/lcm.h>
#include <signal.h>
#include <stdint.h>

#include "cosmos_controller_telemetry_t.h"
#include "cosmos_control_request_t.h"
#include "cosmos_joint_cmd_t.h"
#include "cosmos_robot_state_t.h"
#include "cosmos_sim_ground_truth_t.h"
#include "rtc/rtc.h"
#include "rtcd_check.h"
#include "rtcd_motors.h"
#include "rtcd_profile.h"
#include "rtc_velest.h"

enum { RTCD_VEL_ZERO = 0, RTCD_VEL_GROUND_TRUTH = 1, RTCD_VEL_ESTIMATOR = 2 };
#define RTCD_HIST_BINS 16
#define RTCD_PRIME_BURST 64 /* datagrams sent to ourselves at init (see rtcd.c) */
/* Consecutive bad STATE samples (non-finite or implausible, each claiming a newer seq)
 * that latch RTCD_FAULT_BAD_SENSOR; fewer are held (the last good sample is used). */
#define RTCD_BAD_SENSOR_N 20
/* Daemon fault bit, reported in telemetry faults beside the core's RTC_FAULT_* bits: it
 * requests an e-stop (latched) and is cleared only by a local reset. */
#define RTCD_FAULT_BAD_SENSOR 0x100u

typedef struct {
  const char *lcm_url;
  const char *prefix;
  int lockstep;            /* 1: tick once per new STATE seq; 0: fixed rate */
  int64_t period_ns;       /* real-time period */
  int velocity_source;     /* RTCD_VEL_* */
  int telemetry_every;     /* publish telemetry every N ticks */
  int64_t stale_us;        /* sensor age that means damping */
  int initial_mode;        /* request until the first REQUEST message */
  double initial_v;        /* its v_target, m/s */
  const rtcd_profile *profile; /* NULL, or deterministic task input (caller-owned) */
  int motor_backend;           /* RTCD_MOTORS_LCM (0, default) or RTCD_MOTORS_CAN */
  const rtc_can_cfg *can;      /* CAN: the motor table (rtcd_motors_table) */
  const rtc_can_ops *can_ops;  /* CAN: NULL = rtc_can_socketcan_ops (tests: a fake bus) */
  void *can_ctx;               /* passed to can_ops */
  int64_t sensor_loss_exit_us; /* real time: once a STATE has come, no STATE for this long
                                  ends the loop (RTCD_RUN_SENSOR_LOSS); 0: never. Longer
                                  than stale_us, so the controller has damped by then */
  /* Local reset (ISO 13850: a deliberate act on the robot's host, e.g. SIGUSR1 to
   * rt_control): when set, the next tick clears the latched e-stop and faults (core, CAN,
   * RTCD_FAULT_BAD_SENSOR), goes idle, and clears it. Motion then needs a new REQUEST.
   * NULL: no local reset. LCM can never reset. */
  volatile sig_atomic_t *local_reset;
  int lcm_any_source;          /* 1: no source filter on the LCM sockets (a host that is
                                  itself isolated) */
} rtcd_config;

typedef struct {
  int64_t n;
  int64_t max_ns;
  int32_t bins[RTCD_HIST_BINS]; /* bin i: < 2^i us (last bin: everything above) */
} rtcd_hist;

typedef struct {
  rtcd_config cfg;
  lcm_t *lcm;
  char ch_state[64], ch_cmd[64], ch_req[64], ch_tel[64], ch_gt[64], ch_mot[64];
  rtcd_motors mot;                 /* motor backend (LCM: CMD; CAN: rtc_can) */
  rtc_controller ctl;
  rtc_velest est;                 /* InEKF velocity (RTCD_VEL_ESTIMATOR) */
  rtc_request req;
  rtc_sensors sens;
  rtc_output out;
  cosmos_robot_state_t state;      /* last decoded STATE */
  cosmos_sim_ground_truth_t gt;    /* last decoded GROUND_TRUTH */
  int64_t state_rx_us;             /* monotonic arrival time of the last STATE */
  int64_t state_arrival_ns;        /* monotonic kernel receive time of the last STATE */
  int64_t phase_shift_ns;          /* real time: total the tick grid moved to follow STATE */
  int64_t last_seq, ticked_seq;    /* newest STATE seq; the seq last answered */
  int have_state, new_state;
  int resend_cmd;      /* lockstep: a repeated STATE asks for the last CMD again */
  int64_t ticks, deadline_misses, rx_dropped, rx_state, rx_req, rx_gt, rx_repeats;
  int64_t cmd_resends; /* lockstep CMDs republished for repeated STATEs */
  /* Rejections by kind (RTCD_RX_*), per channel; [RTCD_RX_OK] counts the accepted. */
  int64_t rej_state[RTCD_RX_KINDS], rej_req[RTCD_RX_KINDS], rej_gt[RTCD_RX_KINDS];
  rtcd_state_ref sref;     /* the last accepted STATE */
  int64_t req_utime;       /* utime of the last accepted REQUEST */
  int bad_run;             /* consecutive bad STATE samples claiming a newer seq */
  uint32_t daemon_faults;  /* RTCD_FAULT_* (latched; local reset only) */
  int await_request;       /* after a local reset: idle until a new REQUEST */
  int64_t local_resets;
  int64_t stance_switches;         /* walk-mode changes of out.stance (steps taken) */
  int32_t last_compute_ns, last_latency_ns;
  rtcd_hist compute, latency;
  unsigned char cmd_buf[1024], tel_buf[2048], mot_buf[1024];
  int32_t *latency_samples; /* optional caller-owned array for exact percentiles (bench) */
  int64_t latency_cap;      /* its length */
} rtcd;

/* Monotonic clock, ns. */
int64_t rtcd_now_ns(void);

/* Real time: how far (ns, + = later) to move the next tick so that ticks settle
 * RTCD_PHASE_TARGET (a quarter period) after each STATE's arrival. The simulator (or the
 * robot's sensor frame) runs its own clock; a CMD must answer the current STATE, so a
 * tick just before the STATE arrives, or too late for its answer to make the period,
 * would answer every STATE one period late. fresh: this tick consumed a new STATE that
 * arrived age_ns before it. At most a twentieth of a period per tick. */
int64_t rtcd_phase_adjust(int fresh, int64_t age_ns, int64_t period_ns);
/* Creates the LCM instance and subscriptions. Returns 0, or -1 with a message in err. */
int rtcd_init(rtcd *d, const rtcd_config *cfg, char *err, int errlen);
void rtcd_destroy(rtcd *d);
/* Handles pending messages; waits up to timeout_ms for the first. Returns the number
 * handled, or -1 on an LCM error. */
int rtcd_poll(rtcd *d, int timeout_ms);
/* One controller tick with the newest state: step the core, publish CMD (+ telemetry). */
void rtcd_tick(rtcd *d, int64_t wake_latency_ns);
/* The loops. They return when *stop is set or after max_ticks (<= 0: no limit); lockstep
 * also returns RTCD_RUN_TIMEOUT if no state came for timeout_ms, real time
 * RTCD_RUN_SENSOR_LOSS after sensor_loss_exit_us without a STATE. Return 0 on a normal
 * stop, -1 on an LCM error. */
enum { RTCD_RUN_TIMEOUT = -2, RTCD_RUN_SENSOR_LOSS = -3 };
int rtcd_run_realtime(rtcd *d, volatile sig_atomic_t *stop, int64_t max_ticks);
int rtcd_run_lockstep(rtcd *d, volatile sig_atomic_t *stop, int64_t max_ticks, int timeout_ms);
/* Sends n damping commands (answering the newest seq). */
void rtcd_send_damping(rtcd *d, int n);
/* Histogram percentile (0..1) as the upper edge of its bin, ns. */
int64_t rtcd_hist_percentile(const rtcd_hist *h, double p);
void rtcd_hist_add(rtcd_hist *h, int64_t ns);
#endif
