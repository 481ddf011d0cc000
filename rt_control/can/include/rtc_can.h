/* rtc_can: MIT-mode motor driver over Linux SocketCAN.
 *
 * One raw CAN socket per bus, any number of buses (up to RTC_CAN_MAX_BUSES),
 * kernel filters for the master id and the configured motor ids, error frames
 * on, non-blocking I/O, CAN_RAW_LOOPBACK on, SO_RXQ_OVFL drop counting.
 *
 * Each rtc_can_tick(): drain the replies that arrived since the last tick,
 * match them to motors by id, supervise (missing replies, error frames), then
 * send exactly one frame per motor: the MIT command, or, once any fault is
 * latched, the safe state: every motor that still answers is damped (MIT
 * command kp 0, kd = cfg.damp_kd, tau_ff 0) and every lost motor (no reply,
 * driver error, or on a bus with a bus fault) is commanded off (FD, exit
 * motor mode). Faults stay latched until rtc_can_reset_faults(). All storage is in the caller-owned rtc_can struct;
 * tick does no allocation, no printing and never blocks.
 *
 * The socket calls go through rtc_can_ops so that host tests can run the state
 * machine against a fake bus (the host kernel has no AF_CAN). */
#ifndef RTC_CAN_H
#define RTC_CAN_H

#include <linux/can.h>
#include <stddef.h>
#include <stdint.h>

#include "mitcan.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RTC_CAN_MAX_BUSES 8
#define RTC_CAN_MAX_MOTORS 16
#define RTC_CAN_IFNAMSIZ 16       /* = IFNAMSIZ, including the NUL */
#define RTC_CAN_RX_BUDGET 64      /* frames read per bus per tick at most */
#define RTC_CAN_RX_BATCH 16       /* frames per recv_many call */
#define RTC_CAN_MAX_LOAD 0.80     /* bus-load limit, fraction of bitrate */
#define RTC_CAN_DEFAULT_MISS_TICKS 3
#define RTC_CAN_DEFAULT_DAMP_KD 3.0 /* N·m·s/rad, = rtc_params_default's kd_damp */

/* Worst-case bits on the wire of a classic standard-id frame with n data
 * bytes, bit stuffing and the 3-bit interframe space included:
 * 47 + 8n + floor((34 + 8n - 1) / 4). n = 8 gives 135, n = 6 gives 115. */
unsigned rtc_can_frame_bits(unsigned n_data);

typedef struct {
  char ifname[RTC_CAN_IFNAMSIZ]; /* e.g. "can0", "vcan1" */
  uint32_t bitrate;              /* bit/s, e.g. 1000000 */
} rtc_can_bus_cfg;

typedef struct {
  uint8_t bus;           /* index into rtc_can_cfg.bus */
  uint16_t id;           /* CAN id of the motor, 1..0x7FF, != master_id */
  mitcan_actuator type;  /* range table */
  uint8_t reply_len;     /* 6, 7 or 8; 0 = the type's default */
} rtc_can_motor_cfg;

typedef struct {
  int n_buses;
  rtc_can_bus_cfg bus[RTC_CAN_MAX_BUSES];
  int n_motors; /* motor i is joint i (docs/CONVENTIONS.md order) */
  rtc_can_motor_cfg motor[RTC_CAN_MAX_MOTORS];
  double rate_hz;     /* tick rate, Hz (for the bus-load check) */
  int miss_ticks;     /* this many ticks in a row without an expected reply
                         latch RTC_CAN_MFAULT_NO_REPLY; >= 1 */
  uint16_t master_id; /* CAN id replies are sent with (firmware CAN_MASTER) */
  double damp_kd;     /* safe state: damping gain of the motors that still
                         answer, N·m·s/rad, finite and >= 0 */
} rtc_can_cfg;

/* Fills cfg with no buses or motors, 1 kHz, miss_ticks 3, master id 0,
 * damp_kd RTC_CAN_DEFAULT_DAMP_KD. */
void rtc_can_cfg_default(rtc_can_cfg *cfg);

typedef enum {
  RTC_CAN_OK = 0,
  RTC_CAN_EINVAL = -1,   /* configuration or argument invalid */
  RTC_CAN_EBUSLOAD = -2, /* a bus would exceed RTC_CAN_MAX_LOAD */
  RTC_CAN_EOPEN = -3,    /* a socket call failed at init */
  RTC_CAN_ESTATE = -4    /* request not allowed in this state */
} rtc_can_err;

/* Socket operations. fd is whatever open returned. */
typedef struct {
  /* Opens a non-blocking raw socket bound to ifname with these filters and
   * error mask, loopback on, SO_RXQ_OVFL on. Returns fd >= 0, or -errno and
   * sets *failed_call to the name of the call that failed. */
  int (*open)(void *ctx, const char *ifname, const struct can_filter *filters,
              int n_filters, can_err_mask_t err_mask, const char **failed_call);
  /* Writes one frame. Returns 0 or -errno (-EAGAIN/-ENOBUFS: queue full). */
  int (*send)(void *ctx, int fd, const struct can_frame *frame);
  /* Reads one frame without blocking. Returns 1 (frame read), 0 (nothing
   * pending) or -errno (-EMSGSIZE: a read of the wrong size). Sets *drops to
   * the socket's cumulative kernel drop count when the kernel reports it. */
  int (*recv)(void *ctx, int fd, struct can_frame *frame, uint32_t *drops);
  void (*close)(void *ctx, int fd);
  /* Optional (NULL: the driver calls send/recv per frame). Batches cost one
   * syscall per bus and tick (sendmmsg/recvmmsg).
   * send_many writes frames[0..n-1] in order: returns how many were written
   * (>= 1), or -errno if the first one failed.
   * recv_many reads up to max frames without blocking: returns how many (0:
   * nothing pending) or -errno; bad_size[k] = 1 marks a read of the wrong
   * size; *drops as for recv. */
  int (*send_many)(void *ctx, int fd, const struct can_frame *frames, int n);
  int (*recv_many)(void *ctx, int fd, struct can_frame *frames, uint8_t *bad_size,
                   int max, uint32_t *drops);
} rtc_can_ops;

/* The real SocketCAN implementation (rtc_can_socket.c). */
extern const rtc_can_ops rtc_can_socketcan_ops;

/* Driver-level faults (latched) and warnings (latched, not safety-relevant). */
enum {
  RTC_CAN_FAULT_NO_REPLY = 1u << 0,    /* some motor missed miss_ticks replies */
  RTC_CAN_FAULT_BUS_OFF = 1u << 1,     /* error frame: controller bus-off */
  RTC_CAN_FAULT_CONTROLLER = 1u << 2,  /* error frame: error-passive/overflow */
  RTC_CAN_FAULT_MOTOR_ERROR = 1u << 3, /* a reply carried a driver error code */
  RTC_CAN_FAULT_BAD_INPUT = 1u << 4,   /* non-finite command input */
  RTC_CAN_FAULT_SEND = 1u << 5,        /* write failed other than queue-full */
  RTC_CAN_FAULT_RECV = 1u << 6         /* read failed other than EAGAIN */
};
enum {
  RTC_CAN_WARN_ACK = 1u << 0,        /* error frame: no ACK on transmission */
  RTC_CAN_WARN_CTRL = 1u << 1,       /* error frame: controller warning level */
  RTC_CAN_WARN_BUS_ERROR = 1u << 2,  /* protocol/transceiver/lost-arb/timeout */
  RTC_CAN_WARN_RESTARTED = 1u << 3,  /* controller restarted */
  RTC_CAN_WARN_KERNEL_DROP = 1u << 4,/* SO_RXQ_OVFL counted drops */
  RTC_CAN_WARN_TX_FULL = 1u << 5,    /* a write found the queue full */
  RTC_CAN_WARN_CLAMPED = 1u << 6     /* a command was clamped to its range */
};
/* Per-motor faults. */
enum {
  RTC_CAN_MFAULT_NO_REPLY = 1u << 0,
  RTC_CAN_MFAULT_MOTOR_ERROR = 1u << 1,
  RTC_CAN_MFAULT_BAD_INPUT = 1u << 2
};

/* Short name of one fault bit (e.g. "bus-off"), or "?". */
const char *rtc_can_fault_name(uint32_t bit);

/* Decoded error frame (linux/can/error.h). */
typedef struct {
  uint32_t classes; /* can_id & CAN_ERR_MASK: CAN_ERR_BUSOFF, CAN_ERR_ACK, ... */
  uint8_t ctrl;     /* data[1] when CAN_ERR_CRTL: CAN_ERR_CRTL_* */
  uint32_t faults;  /* RTC_CAN_FAULT_* this frame latches */
  uint32_t warns;   /* RTC_CAN_WARN_* this frame sets */
} rtc_can_bus_error;

/* Decodes an error frame. Returns 1 if f is an error frame (out filled), else
 * 0. Pure function; any 16 bytes are safe input. */
int rtc_can_decode_error(const struct can_frame *f, rtc_can_bus_error *out);

typedef struct {
  uint64_t tx;           /* frames written */
  uint64_t tx_fail;      /* writes that failed */
  uint64_t rx;           /* frames read (all kinds) */
  uint64_t rx_reply;     /* valid replies matched to a motor */
  uint64_t rx_badlen;    /* replies of a length other than 6..8 */
  uint64_t rx_unknown;   /* replies naming a motor not on this bus */
  uint64_t rx_malformed; /* RTR, extended-id, wrong-size reads */
  uint64_t rx_unsolicited; /* replies with no command outstanding */
  uint64_t err_frames;   /* error frames read */
  uint32_t kernel_drops; /* SO_RXQ_OVFL, cumulative */
  uint32_t err_classes;  /* OR of CAN_ERR_* classes seen */
} rtc_can_bus_stats;

typedef struct {
  uint64_t tx_cmd;     /* frames sent to this motor */
  uint64_t rx_reply;   /* replies received */
  uint32_t faults;     /* RTC_CAN_MFAULT_* */
  uint64_t fault_tick; /* tick on which the first fault latched */
  uint64_t fault_last_reply_tick; /* last_reply_tick when it latched */
  uint64_t fault_unanswered_tick; /* when it latched: tick that sent the
                                     oldest command still unanswered */
  uint64_t last_reply_tick; /* tick whose receive stage read the last reply */
} rtc_can_motor_stats;

/* One motor's measurement after a tick, from its latest reply. */
typedef struct {
  double q;         /* position, rad */
  double qd;        /* velocity, rad/s */
  double tau;       /* torque estimate, N·m */
  double current;   /* A */
  double vbus;      /* V (7-byte replies), else 0 */
  int temp_c;       /* °C (8-byte replies), else 0 */
  uint8_t error;    /* driver error code (8-byte replies) */
  uint8_t fresh;    /* 1: a reply arrived during this tick */
  uint8_t valid;    /* 1: some reply has arrived since init */
  uint32_t age;     /* ticks since the last reply */
  uint32_t faults;  /* RTC_CAN_MFAULT_* */
} rtc_can_meas;

typedef enum { RTC_CAN_DISABLED = 0, RTC_CAN_ENABLED = 1 } rtc_can_mode;

typedef enum {
  RTC_CAN_REQ_NONE = 0,
  RTC_CAN_REQ_ENABLE, /* next tick sends FC (enter motor mode), then commands */
  RTC_CAN_REQ_DISABLE,/* next tick sends FD (exit motor mode), then nothing */
  RTC_CAN_REQ_ZERO    /* next tick sends FE (zero position); disabled only */
} rtc_can_request;

/* Internal per-motor state. */
typedef struct {
  const mitcan_range *range;
  uint8_t reply_len;
  uint32_t outstanding; /* frames sent minus replies matched */
  uint64_t oldest_tick; /* tick that sent the oldest unanswered frame */
  uint32_t miss;        /* consecutive ticks with a reply due but none came */
  uint8_t got_reply;    /* reply matched during the current tick */
  uint8_t off_sent;     /* the safe state commanded it off (FD) */
  mitcan_reply last;
  rtc_can_motor_stats st;
} rtc_can_motor;

typedef struct {
  int fd;
  rtc_can_bus_stats st;
  uint8_t last_ctrl;
  uint32_t faults; /* RTC_CAN_FAULT_* latched on this bus (bus-off, controller,
                      send, recv): its motors count as lost */
} rtc_can_bus;

/* The driver. Caller-owned; fields are read-only outside rtc_can.c. */
typedef struct {
  rtc_can_cfg cfg;
  const rtc_can_ops *ops;
  void *ops_ctx;
  rtc_can_bus bus[RTC_CAN_MAX_BUSES];
  rtc_can_motor motor[RTC_CAN_MAX_MOTORS];
  uint64_t tick;
  uint32_t faults; /* RTC_CAN_FAULT_*, latched */
  uint32_t warns;  /* RTC_CAN_WARN_*, latched */
  rtc_can_mode mode;
  rtc_can_request pending;
  int open;
} rtc_can;

/* Checks cfg: ranges, unique ids, and the bus load of every bus. Returns
 * RTC_CAN_OK, RTC_CAN_EINVAL or RTC_CAN_EBUSLOAD, and writes one clear
 * sentence into msg (msg may be NULL). */
rtc_can_err rtc_can_check_config(const rtc_can_cfg *cfg, char *msg, size_t n);

/* Checks cfg, then opens one socket per bus through ops (ctx is passed to
 * every op). On error nothing stays open and msg says why. */
rtc_can_err rtc_can_init(rtc_can *d, const rtc_can_cfg *cfg,
                         const rtc_can_ops *ops, void *ctx, char *msg,
                         size_t n);
void rtc_can_close(rtc_can *d);

/* Queues an enable/disable/zero sequence for the next tick. Returns
 * RTC_CAN_OK or RTC_CAN_ESTATE (zero while enabled, or a request pending). */
rtc_can_err rtc_can_request_seq(rtc_can *d, rtc_can_request req);

/* One control tick. Arrays are cfg.n_motors long, indexed like cfg.motor;
 * tau is required (N·m), q_des (rad), qd_des (rad/s), kp (N·m/rad) and kd
 * (N·m·s/rad) may be NULL for zero. meas (n_motors long) may be NULL.
 * Returns the latched RTC_CAN_FAULT_* mask: 0 means the commands were sent as
 * given; non-zero means the safe state was sent: rtc_can_motor_lost(d, i)
 * motors got FD (off), the others the damping command (kp 0, kd damp_kd,
 * tau_ff 0, p_des 0, v_des 0). */
uint32_t rtc_can_tick(rtc_can *d, const double *tau, const double *q_des,
                      const double *qd_des, const double *kp, const double *kd,
                      rtc_can_meas *meas);

/* Receive stage only: drains the sockets now and matches replies, without
 * sending. For lockstep loops that wait for the replies before the next tick
 * (poll() the fds of rtc_can_fd first). Replies read here count for the next
 * tick's supervision. Returns how many motors still await a reply. */
int rtc_can_receive(rtc_can *d);

/* The socket of bus b (for poll()), or -1. */
int rtc_can_fd(const rtc_can *d, int b);

/* 1 if motor i counts as lost: it latched no-reply or a driver error, or its
 * bus latched a bus fault. While any fault is latched a lost motor is
 * commanded off and the others are damped. */
int rtc_can_motor_lost(const rtc_can *d, int i);

/* The safe-state command of motor i (the damping command, or FD if lost)
 * into out. */
void rtc_can_safe_frame(const rtc_can *d, int i, uint8_t out[MITCAN_CMD_LEN]);

/* Clears latched faults, warnings and miss counters (a deliberate local act:
 * nothing in the driver calls it). If the safe state commanded motors off
 * while enabled, the next tick re-sends the enable sequence (FC). */
void rtc_can_reset_faults(rtc_can *d);

/* Replies still missing: sum over motors of frames sent minus replies. */
uint64_t rtc_can_outstanding(const rtc_can *d);

#ifdef __cplusplus
}
#endif

#endif /* RTC_CAN_H */
