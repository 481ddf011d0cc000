#include "bridge.hpp"

#include <poll.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "cosmos_sim_status_t.h"
#include "lcm_local.h"
#include "lcm_quiet.hpp"

namespace simb {
namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// Encode buffers: static, so publishing never allocates.
uint8_t g_state_buf[2048], g_gt_buf[4096], g_status_buf[512];
cosmos_robot_state_t g_state;
cosmos_sim_ground_truth_t g_gt;

// Lockstep: while no answer comes, the same state is sent again this often, so a
// commander that starts late, or a lost datagram, does not stall the run.
constexpr double kResendS = 0.02;

void sleep_until(double t) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(t);
  ts.tv_nsec = static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR && !g_stop) {
  }
}

}  // namespace

double mono_now() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Bridge::~Bridge() {
  if (lcm_) lcm_destroy(lcm_);
}

std::string Bridge::setup() {
  if (opt_.model.empty()) opt_.model = default_model_path();
  WorldConfig wc;
  wc.slope_rad = opt_.slope_deg * M_PI / 180.0;
  wc.mass_scale = opt_.mass_scale;
  wc.pushes = opt_.pushes;
  wc.gyro_noise = opt_.gyro_noise;
  wc.accel_noise = opt_.accel_noise;
  wc.enc_noise = opt_.enc_noise;
  wc.encvel_noise = opt_.encvel_noise;
  wc.seed = opt_.seed;
  std::string err;
  world_ = World::create(opt_.model, wc, &err);
  if (!world_) return err;
  const double period = 1.0 / opt_.rate_hz;
  substeps_ = static_cast<int>(std::lround(period / world_->timestep()));
  if (substeps_ < 1 || std::fabs(substeps_ * world_->timestep() - period) > 1e-9)
    return "the control period must be a whole number of model timesteps";
  std::string lcm_says;
  const bool filtered = opt_.lcm_url.compare(0, 4, "udpm") == 0 && !opt_.lcm_any_source;
  if (filtered) lcm_local_arm();  // filtered before bound
  lcm_ = create_lcm_quietly(opt_.lcm_url, &lcm_says);
  if (!lcm_) return "cannot open LCM at '" + opt_.lcm_url + "': " + lcm_says;
  ch_state_ = opt_.prefix + "STATE";
  ch_cmd_ = opt_.prefix + "CMD";
  ch_gt_ = opt_.prefix + "GROUND_TRUTH";
  ch_status_ = opt_.prefix + "SIM_STATUS";
  if (opt_.motors == "can") {  // commands come as CAN frames; no CMD subscription
    can_.reset(new CanMotors());
    err = can_->open(opt_.can_if, &rtc_can_socketcan_ops, nullptr);
    if (!err.empty()) return "CAN motors: " + err;
  } else {
    lcm_subscription_t* sub = lcm_subscribe(lcm_, ch_cmd_.c_str(), &Bridge::on_cmd, this);
    if (!sub) return "cannot subscribe to " + ch_cmd_;
    lcm_subscription_set_queue_capacity(sub, 1000);
  }
  if (filtered) {  // only this host talks to the simulator
    // LCM's send socket, and its receive socket when CMD is subscribed.
    char e[160];
    if (lcm_local_lock(can_ ? 1 : 2, e, sizeof e) < 0) return e;
  }
  ring_.resize(static_cast<size_t>(opt_.latency_periods) + 1);
  for (Queued& q : ring_) {
    safe_cmd(opt_.safe_kd, 0, &q.cmd);
    q.safe = true;
  }
  if (!opt_.video.empty()) {
    video_.reset(new Renderer());
    err = video_->open(world_->model(), opt_.video, opt_.video_w, opt_.video_h, opt_.video_fps);
    if (!err.empty()) return "video: " + err;
  }
  return "";
}

// Sorts an incoming CMD. Only a good command changes what the robot does: it must decode,
// be finite and plausible, answer the state last sent (seq, and a utime not after that
// state's nor before the last accepted command's), and be the first to answer it. Anything
// else is dropped and counted by kind; it never forces damping (only the absence of good
// commands does: the lockstep wait, or cmd_timeout_ms in real time).
void Bridge::on_cmd(const lcm_recv_buf_t* rbuf, const char*, void* self_v) {
  Bridge* self = static_cast<Bridge*>(self_v);
  Counters& c = self->sum_.c;
  cosmos_joint_cmd_t msg;
  const int size = rbuf->data_size > INT_MAX ? -1 : static_cast<int>(rbuf->data_size);
  const CmdVerdict v = check_cmd(rbuf->data, size, &msg, self->world_->tau_max());
  if (v == CmdVerdict::kBadDecode) { ++c.rejected_decode; return; }
  if (v == CmdVerdict::kNonFinite) { ++c.rejected_nonfinite; return; }
  if (v == CmdVerdict::kImplausible) { ++c.rejected_implausible; return; }
  if (msg.seq != self->seq_) { ++c.rejected_stale; return; }
  if (self->answered_seq_ == self->seq_) { ++c.rejected_duplicate; return; }
  if (msg.utime > g_state.utime || msg.utime < self->last_cmd_utime_) {
    ++c.rejected_time;
    return;
  }
  ++c.cmds_ok;
  self->answer_ = msg;
  self->answered_seq_ = self->seq_;
  self->last_cmd_utime_ = msg.utime;
  self->last_ok_wall_ = mono_now();
  self->answered_ = true;
  self->answer_safe_ = false;
}

void Bridge::publish_state() {
  const double t0 = mono_now();
  world_->read_state(seq_, &g_state);
  int n = cosmos_robot_state_t_encode(g_state_buf, 0, sizeof g_state_buf, &g_state);
  if (n > 0) lcm_publish(lcm_, ch_state_.c_str(), g_state_buf, n);
  sum_.publish_s += mono_now() - t0;
}

void Bridge::publish_truth() {
  if (opt_.gt_every <= 0 || seq_ % opt_.gt_every != 0) return;
  const double t0 = mono_now();
  world_->read_ground_truth(seq_, &g_gt);
  const int n = cosmos_sim_ground_truth_t_encode(g_gt_buf, 0, sizeof g_gt_buf, &g_gt);
  if (n > 0) lcm_publish(lcm_, ch_gt_.c_str(), g_gt_buf, n);
  sum_.publish_s += mono_now() - t0;
}

void Bridge::publish_status() {
  cosmos_sim_status_t st;
  const Counters& c = sum_.c;
  st.utime = std::llround(world_->time() * 1e6);
  st.steps = c.steps;
  st.cmds_ok = c.cmds_ok;
  st.rejected_decode = c.rejected_decode;
  st.rejected_nonfinite = c.rejected_nonfinite;
  st.rejected_stale = c.rejected_stale;
  st.damping_fallbacks = c.damping_fallbacks;
  st.rejected_implausible = c.rejected_implausible;
  st.rejected_duplicate = c.rejected_duplicate;
  st.rejected_time = c.rejected_time;
  st.mujoco_warnings = world_->warnings(sum_.c.mujoco_warning);
  const double wall = mono_now() - wall_start_;
  st.realtime_factor = wall > 0 ? world_->time() / wall : 0;
  int n = cosmos_sim_status_t_encode(g_status_buf, 0, sizeof g_status_buf, &st);
  if (n > 0) lcm_publish(lcm_, ch_status_.c_str(), g_status_buf, n);
}

void Bridge::maybe_render() {
  if (!video_ || world_->time() + 1e-9 < next_frame_t_) return;
  next_frame_t_ += 1.0 / opt_.video_fps;
  std::string err = video_->frame(world_->model(), const_cast<mjData*>(world_->data()));
  if (err.empty()) ++sum_.c.video_frames;
}

// Runs one control period on the command that has waited latency_periods ticks.
void Bridge::step_period(const cosmos_joint_cmd_t& chosen, bool chosen_safe) {
  ring_[ring_pos_] = {chosen, chosen_safe};
  ring_pos_ = (ring_pos_ + 1) % ring_.size();
  const Queued& applied = ring_[ring_pos_];  // the oldest entry
  if (applied.safe) ++sum_.c.damping_fallbacks;
  const double t0 = mono_now();
  world_->advance(applied.cmd, substeps_);
  sum_.step_s += mono_now() - t0;
  ++sum_.c.steps;
  ++seq_;
  const double z = world_->torso_height();
  if (z < sum_.min_torso_z) sum_.min_torso_z = z;
  if (z > sum_.max_torso_z) sum_.max_torso_z = z;
  if (opt_.rate_hz >= 10 && sum_.c.steps % static_cast<long long>(opt_.rate_hz / 10) == 0)
    publish_status();
  maybe_render();
}

bool Bridge::wait_can(int timeout_ms) {
  pollfd fds[RTC_CAN_MAX_BUSES];
  const std::vector<int>& f = can_->fds();
  const nfds_t n = static_cast<nfds_t>(f.size());
  for (nfds_t b = 0; b < n; ++b) fds[b] = {f[b], POLLIN, 0};
  poll(fds, n, timeout_ms);
  if (!can_->drain()) return false;
  if (!can_->all_received()) return false;
  can_->command(seq_, &answer_);
  answer_safe_ = false;
  ++sum_.c.cmds_ok;
  return true;
}

Bridge::Wait Bridge::wait_for_answer() {
  const double deadline = mono_now() + 1e-3 * opt_.timeout_ms;
  double next_resend = mono_now() + kResendS;
  while (!answered_) {
    if (g_stop) return Wait::kStopped;
    const double now = mono_now();
    if (now >= deadline) return Wait::kTimeout;
    if (now >= next_resend) {  // the same bytes again: the stream stays deterministic
      lcm_publish(lcm_, ch_state_.c_str(), g_state_buf,
                  cosmos_robot_state_t_encoded_size(&g_state));
      ++sum_.c.state_resends;
      next_resend = now + kResendS;
    }
    const double wait = std::min(deadline, next_resend) - now;
    if (can_) {
      answered_ = wait_can(1 + static_cast<int>(wait * 1e3));
      continue;
    }
    if (lcm_handle_timeout(lcm_, 1 + static_cast<int>(wait * 1e3)) < 0)
      return g_stop ? Wait::kStopped : Wait::kLcmError;
  }
  return Wait::kAnswered;
}

int Bridge::run_lockstep() {
  cosmos_joint_cmd_t safe;
  while (!g_stop) {
    if (opt_.duration > 0 && world_->time() >= opt_.duration - 1e-9) break;
    answered_ = false;
    publish_state();
    if (can_) {
      can_->reply_and_next_period(g_state);  // the joints' answer to the last frames
      can_->set_time(world_->time());        // the motors' command watchdog, in sim time
    }
    publish_truth();  // before the wait: measured faster than after the answer
    const double t0 = mono_now();
    const Wait w = wait_for_answer();
    sum_.wait_s += mono_now() - t0;
    if (w == Wait::kStopped) break;
    if (w == Wait::kLcmError) return finish(kExitRuntime, "LCM receive failed");
    if (w == Wait::kTimeout) {
      char b[256];
      std::snprintf(b, sizeof b,
                    "lockstep timeout: no command answering seq %lld on %s within %d ms",
                    seq_, ch_cmd_.c_str(), opt_.timeout_ms);
      return finish(kExitTimeout, b);
    }
    safe_cmd(opt_.safe_kd, seq_, &safe);
    step_period(answer_safe_ ? safe : answer_, answer_safe_);
  }
  publish_state();
  if (can_) can_->reply_and_next_period(g_state);
  publish_truth();
  return finish(kExitOk, "");
}

// Wall-clock paced: publish the state at the start of each period, sleep to its end,
// take the newest good command (damping if none came for cmd_timeout_ms), step.
int Bridge::run_realtime() {
  const double period = 1.0 / opt_.rate_hz;
  cosmos_joint_cmd_t safe;
  double t_next = mono_now();
  last_ok_wall_ = -1;
  while (!g_stop) {
    if (opt_.duration > 0 && world_->time() >= opt_.duration - 1e-9) break;
    publish_state();
    const double t_pub = mono_now();
    publish_truth();
    t_next += period;
    sleep_until(t_next);
    const double t_wake = mono_now();
    if (t_wake > t_next + period) ++sum_.c.late_wakeups;
    // A period caught up behind a late one gives the controller almost no time to answer
    // its STATE: its answer comes after the next STATE and is stale. Counted, so that a
    // test can tell answers lost to the machine's timing from answers lost to the bridge.
    if (t_wake - t_pub < 0.5 * period) ++sum_.c.short_windows;
    while (lcm_handle_timeout(lcm_, 0) > 0) {
    }
    const bool fresh =
        last_ok_wall_ >= 0 && mono_now() - last_ok_wall_ <= 1e-3 * opt_.cmd_timeout_ms;
    if (!fresh) ++sum_.c.cmd_timeouts;
    const bool use_safe = !fresh;
    safe_cmd(opt_.safe_kd, seq_, &safe);
    step_period(use_safe ? safe : answer_, use_safe);
    if (mono_now() > t_next + 0.1) t_next = mono_now();  // far behind: do not burst
  }
  publish_state();
  publish_truth();
  return finish(kExitOk, "");
}

int Bridge::finish(int code, const std::string& error) {
  // A signal before the duration: the run is partial (duration 0 runs until a signal).
  interrupted_ = g_stop && opt_.duration > 0 && world_->time() < opt_.duration - 1e-9;
  sum_.sim_time = world_->time();
  sum_.wall_s = mono_now() - wall_start_;
  sum_.rtf = sum_.wall_s > 0 ? sum_.sim_time / sum_.wall_s : 0;
  sum_.final_torso_z = world_->torso_height();
  sum_.c.vel_limit_clips = world_->vel_limit_clips();
  sum_.result = !error.empty() ? error : interrupted_ ? "interrupted" : "ok";
  sum_.c.mujoco_warnings = world_->warnings(sum_.c.mujoco_warning);
  if (sum_.c.mujoco_warnings > 0)
    std::fprintf(stderr, "sim_bridge: MuJoCo warnings: %lld (per kind: see mujoco_warning)\n",
                 sum_.c.mujoco_warnings);
  publish_status();
  if (video_) {
    std::string err = video_->close();
    if (!err.empty() && code == kExitOk) {
      sum_.result = "video: " + err;
      code = kExitRuntime;
    }
  }
  if (code != kExitOk) std::fprintf(stderr, "sim_bridge: %s\n", sum_.result.c_str());
  if (can_) {
    const CanMotors::Counters& k = can_->counters();
    std::fprintf(stderr, "sim_bridge: CAN motors: rx %lld commands %lld special %lld ignored %lld "
                 "replies %lld send failures %lld watchdog exits %lld\n", k.rx, k.commands,
                 k.specials, k.ignored, k.replies, k.send_fail, k.watchdog_exits);
  }
  if (!opt_.quiet) std::printf("%s\n", summary_line(sum_).c_str());
  if (!opt_.summary.empty()) {
    std::string err = write_summary_json(opt_.summary, sum_);
    if (!err.empty()) {
      std::fprintf(stderr, "sim_bridge: summary: %s\n", err.c_str());
      if (code == kExitOk) code = kExitRuntime;
    }
  }
  std::fflush(stdout);
  return code;
}

int Bridge::run() {
  std::string err = setup();
  if (!err.empty()) {
    std::fprintf(stderr, "sim_bridge: %s\n", err.c_str());
    return kExitSetup;
  }
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg must not kill the bridge
  sum_.mode = opt_.realtime ? "realtime" : "lockstep";
  sum_.torso_z0 = sum_.min_torso_z = sum_.max_torso_z = world_->torso_height();
  wall_start_ = mono_now();
  maybe_render();
  return opt_.realtime ? run_realtime() : run_lockstep();
}

}  // namespace simb
