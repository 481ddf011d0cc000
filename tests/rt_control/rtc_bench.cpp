// rtc_bench: per-tick compute of rtc_step on realistic inputs (MuJoCo closed loop,
// stepping in place; only rtc_step is timed), static RAM of the core, and optionally the
// daemon's 1 kHz wake-up latency (rtcd_run_realtime with SCHED_FIFO).
//   rtc_bench [--ticks N] [--latency-ticks N --priority P --cpu C]
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "mj_harness.hpp"

extern "C" {
#include "rtcd.h"
}

namespace {

int64_t now_ns() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000LL + t.tv_nsec;
}

template <class T>
void print_pct(const char* what, std::vector<T> v, double unit, const char* u) {
  std::sort(v.begin(), v.end());
  auto at = [&](double p) { return (double)v[std::min(v.size() - 1, (size_t)(p * v.size()))] / unit; };
  std::printf("%s: n=%zu p50=%.2f %s p99=%.2f %s max=%.2f %s\n", what, v.size(), at(0.5), u,
              at(0.99), u, (double)v.back() / unit, u);
}

// Closed loop in MuJoCo: stand 1 s, then step in place; time each rtc_step alone.
int compute_bench(int ticks) {
  rtc_params p;
  rtc_params_default(&p);
  rtc_test::Harness h;
  std::string e = h.init(COSMOS_MODEL_DIR "/cosmos.xml", p);
  if (!e.empty()) {
    std::fprintf(stderr, "rtc_bench: %s\n", e.c_str());
    return 1;
  }
  mjModel* m = h.model();
  mjData* d = h.data();
  rtc_controller* c = h.controller();
  rtc_sensors s{};
  rtc_output o{};
  std::vector<int32_t> ns, ns_est;
  ns.reserve(ticks);
  ns_est.reserve(ticks);
  static rtc_velest est;
  rtc_velest_init(&est, rtc_robot());
  for (int k = 0; k < ticks + 1000; ++k) {
    rtc_request r{k < 1000 ? RTC_MODE_STAND : RTC_MODE_WALK, 0.0, 0.0};
    h.read_sensors(&s);
    double v[3];
    const int64_t te = now_ns();
    rtc_velest_step(&est, &s, s.t_us, v);  // timed alone; the loop keeps the ground-truth input
    if (k >= 1000) ns_est.push_back((int32_t)(now_ns() - te));
    const int64_t t0 = now_ns();
    rtc_step(c, &r, &s, s.t_us, &o);
    const int64_t t1 = now_ns();
    if (k >= 1000) ns.push_back((int32_t)(t1 - t0));
    for (int j = 0; j < RTC_NJ; ++j) d->ctrl[j] = o.tau_ff[j] - o.kd[j] * d->qvel[6 + j];
    mj_step(m, d);
    mj_step(m, d);
  }
  std::printf("closed loop: mode %d, faults 0x%x, steps %d, torso z %.3f\n", c->mode, c->faults,
              c->gg.steps, d->qpos[2]);
  print_pct("rtc_step compute (walk, stepping in place)", ns, 1000.0, "us");
  print_pct("rtc_velest_step (InEKF + feet FK + contacts)", ns_est, 1000.0, "us");
  std::printf("static RAM: rtc_velest %zu B\n", sizeof(rtc_velest));
  return 0;
}

void ram_report() {
  std::printf("static RAM: rtc_controller %zu B (of which rtc_params %zu B, tree scratch %zu B), "
              "rtc_sensors %zu B, rtc_output %zu B, rtc_request %zu B\n",
              sizeof(rtc_controller), sizeof(rtc_params), sizeof(rtc_tree_state),
              sizeof(rtc_sensors), sizeof(rtc_output), sizeof(rtc_request));
  std::printf("gait library (const, flash on an MCU): %d gaits, %lu B incl. robot parameters\n",
              rtc_gaitlib_count(), rtc_gaitlib_bytes());
}

int latency_bench(int ticks, int prio, int cpu) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) std::perror("rtc_bench: mlockall");
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) std::perror("rtc_bench: affinity");
  }
  if (prio > 0) {
    sched_param sp{};
    sp.sched_priority = prio;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) std::perror("rtc_bench: SCHED_FIFO");
  }
  static rtcd d;
  rtcd_config cfg{"udpm://239.255.76.67:7990?ttl=0", "RTCBENCH_", 0, 1000000, RTCD_VEL_ZERO, 1,
                  5000, RTC_MODE_IDLE, 0.0};
  char err[256];
  if (rtcd_init(&d, &cfg, err, sizeof err) != 0) {
    std::fprintf(stderr, "rtc_bench: %s\n", err);
    return 1;
  }
  std::vector<int32_t> lat(ticks);
  d.latency_samples = lat.data();
  d.latency_cap = ticks;
  volatile sig_atomic_t stop = 0;
  rtcd_run_realtime(&d, &stop, ticks);
  lat.resize(std::min<int64_t>(ticks, d.latency.n));
  std::printf("daemon real-time loop: prio %d, %lld deadline misses\n", prio,
              (long long)d.deadline_misses);
  print_pct("wake-up latency", lat, 1000.0, "us");
  rtcd_destroy(&d);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int ticks = 20000, lat_ticks = 0, prio = 0, cpu = -1;
  for (int i = 1; i < argc; ++i) {
    const bool has = i + 1 < argc;
    if (!std::strcmp(argv[i], "--ticks") && has) ticks = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--latency-ticks") && has) lat_ticks = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--priority") && has) prio = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--cpu") && has) cpu = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::puts("usage: rtc_bench [--ticks N] [--latency-ticks N] [--priority P] [--cpu C]   (rtc_step cost)");
      return 0;
    }
    else {
      std::fprintf(stderr, "rtc_bench: bad argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (ticks < 1) {
    std::fprintf(stderr, "rtc_bench: --ticks must be >= 1\n");
    return 2;
  }
  ram_report();
  if (compute_bench(ticks)) return 1;
  return lat_ticks > 0 ? latency_bench(lat_ticks, prio, cpu) : 0;
}
