// The whole loop over LCM: sim_bridge (lockstep) <-> rt_control (lockstep, velocity from
// the invariant EKF, the default) as separate processes. Stand 10 s, then step in place
// 10 s: the torso must stay up and the controller must not e-stop or fault.
#include <gtest/gtest.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

extern "C" {
#include "cosmos_control_request_t.h"
#include "cosmos_controller_telemetry_t.h"
#include "cosmos_sim_ground_truth_t.h"
}

namespace {

const char* kUrl = "udpm://239.255.76.67:7793?ttl=0";
const char* kPrefix = "RTCLOOP_";

pid_t spawn(const std::vector<std::string>& args) {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> v;
    for (const auto& a : args) v.push_back(const_cast<char*>(a.c_str()));
    v.push_back(nullptr);
    execv(v[0], v.data());
    _exit(127);
  }
  return pid;
}

struct Watch {
  double t = 0, z_min = 1e9, z_max = -1e9, tilt_max = 0;
  double x_at_walk = 0, x_end = 0;
  int stance = -1, steps_walk = 0, max_mode = 0, faults = 0, telemetry = 0;
  bool walking = false;
};

void on_gt(const lcm_recv_buf_t* rb, const char*, void* u) {
  auto* w = static_cast<Watch*>(u);
  cosmos_sim_ground_truth_t g;
  if (cosmos_sim_ground_truth_t_decode(rb->data, 0, (int)rb->data_size, &g) < 0) return;
  w->t = g.sim_time;
  w->z_min = std::min(w->z_min, g.base_pos[2]);
  w->z_max = std::max(w->z_max, g.base_pos[2]);
  const double* q = g.base_quat;  // tilt of the torso z axis from vertical
  double zz = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
  w->tilt_max = std::max(w->tilt_max, std::acos(std::max(-1.0, std::min(1.0, zz))));
  w->x_end = g.base_pos[0];
}

void on_tel(const lcm_recv_buf_t* rb, const char*, void* u) {
  auto* w = static_cast<Watch*>(u);
  cosmos_controller_telemetry_t t;
  if (cosmos_controller_telemetry_t_decode(rb->data, 0, (int)rb->data_size, &t) < 0) return;
  w->telemetry++;
  w->max_mode = std::max<int>(w->max_mode, t.mode);
  w->faults |= t.faults;
  if (w->walking && w->stance >= 0 && t.stance != w->stance) w->steps_walk++;
  w->stance = t.stance;
}

void request(lcm_t* l, int mode) {
  cosmos_control_request_t r{};
  r.mode = (int8_t)mode;
  unsigned char buf[256];
  int n = cosmos_control_request_t_encode(buf, 0, sizeof buf, &r);
  lcm_publish(l, (std::string(kPrefix) + "REQUEST").c_str(), buf, n);
}

TEST(LcmClosedLoopTest, SimBridgeAndRtControlStandTenSecondsThenStepInPlaceTenSeconds) {
  lcm_t* l = lcm_create(kUrl);
  ASSERT_NE(l, nullptr);
  Watch w;
  lcm_subscribe(l, (std::string(kPrefix) + "GROUND_TRUTH").c_str(), on_gt, &w);
  lcm_subscribe(l, (std::string(kPrefix) + "TELEMETRY").c_str(), on_tel, &w);
  pid_t ctl = spawn({RTC_CONTROL_BIN, "--lockstep", "--mode",
                     "stand", "--lcm-url", kUrl, "--prefix", kPrefix, "--telemetry-every", "10"});
  usleep(200000);
  pid_t sim = spawn({SIM_BRIDGE_BIN, "--model", COSMOS_MODEL_DIR "/cosmos.xml", "--duration",
                     "20", "--lcm-url", kUrl, "--prefix", kPrefix, "--quiet"});
  int status = 0;
  bool sim_done = false;
  while (!sim_done) {
    lcm_handle_timeout(l, 50);
    if (!w.walking && w.t >= 10.0) {
      w.walking = true;
      w.x_at_walk = w.x_end;
    }
    if (w.walking) request(l, 2 /* MODE_WALK */);  // repeated: a lost datagram is harmless
    sim_done = waitpid(sim, &status, WNOHANG) == sim;
  }
  for (int i = 0; i < 10; ++i) lcm_handle_timeout(l, 30);  // drain what is still queued
  kill(ctl, SIGINT);
  int ctl_status = 0;
  waitpid(ctl, &ctl_status, 0);
  lcm_destroy(l);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "sim_bridge status " << status;
  EXPECT_TRUE(WIFEXITED(ctl_status) && WEXITSTATUS(ctl_status) == 0) << "rt_control " << ctl_status;
  EXPECT_GT(w.t, 19.5) << "sim time reached (last messages may be lost)";
  EXPECT_GT(w.z_min, 0.50) << "torso height";
  EXPECT_LT(w.z_max, 0.60);
  EXPECT_LT(w.tilt_max, 0.25);  // the gaits pitch the torso 0.22 rad stepping in place
  EXPECT_LT(w.max_mode, 3) << "no e-stop";
  EXPECT_EQ(w.faults, 0);
  EXPECT_GT(w.telemetry, 1000);
  EXPECT_GE(w.steps_walk, 15) << "steps while stepping in place";
  EXPECT_LT(std::fabs(w.x_end - w.x_at_walk), 0.2);
  std::printf("LCM loop: z [%.3f %.3f], tilt max %.3f rad, steps %d, x drift %.3f m\n", w.z_min,
              w.z_max, w.tilt_max, w.steps_walk, w.x_end - w.x_at_walk);
}

}  // namespace
