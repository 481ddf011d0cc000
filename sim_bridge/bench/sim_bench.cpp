// sim_bench: figures for docs/benchmarks.md "## sim_bridge", all measured in one run:
//  1. bare mj_step throughput of models/cosmos.xml (same command as the closed loop);
//  2. raw LCM ping-pong round trip between two processes on udpm loopback, with a
//     robot_state_t-sized ping and a joint_cmd_t-sized pong (what one lockstep period moves);
//  3. lockstep closed loop: sim_bridge and the trivial commander null_cmd, two processes;
//  4. the ratio of 3 to (1 + 2).
#include <lcm/lcm.h>
#include <mujoco/mujoco.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bridge.hpp"  // mono_now
#include "cosmos_joint_cmd_t.h"
#include "cosmos_robot_state_t.h"

namespace {

struct Args {
  std::string url = "udpm://239.255.76.67:7990?ttl=0";
  std::string model = simb::default_model_path();
  int steps = 20000;      // bare mj_step count
  int pings = 5000;       // ping-pong round trips
  double sim_s = 10;      // closed-loop sim seconds
  int rounds = 3;         // each measurement repeated, interleaved; medians reported
  bool pong = false;      // child mode
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * (v.size() - 1))];
}

// Bare stepping: the commander's command (zero torque, zero gains) -> zero ctrl.
double bare_step_us(const Args& a) {
  char err[1000] = "";
  mjModel* m = mj_loadXML(a.model.c_str(), nullptr, err, sizeof err);
  if (!m) {
    std::fprintf(stderr, "sim_bench: cannot load model: %s\n", err);
    std::exit(2);
  }
  mjData* d = mj_makeData(m);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "stand"));
  for (int i = 0; i < 200; ++i) mj_step(m, d);
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "stand"));
  const double t0 = simb::mono_now();
  for (int i = 0; i < a.steps; ++i) mj_step(m, d);
  const double us = (simb::mono_now() - t0) * 1e6 / a.steps;
  mj_deleteData(d);
  mj_deleteModel(m);
  return us;
}

struct PingCtx {
  bool got = false;
  lcm_t* lcm = nullptr;
  uint8_t reply[1024];
  int reply_len = 0;
};

void on_pong(const lcm_recv_buf_t*, const char*, void* u) { static_cast<PingCtx*>(u)->got = true; }
void on_ping(const lcm_recv_buf_t*, const char*, void* u) {
  PingCtx* c = static_cast<PingCtx*>(u);
  lcm_publish(c->lcm, "BENCH_PONG", c->reply, c->reply_len);
}

int pong_main(const Args& a) {
  static PingCtx c;
  c.lcm = lcm_create(a.url.c_str());
  if (!c.lcm) return 2;
  cosmos_joint_cmd_t cmd;
  std::memset(&cmd, 0, sizeof cmd);
  c.reply_len = cosmos_joint_cmd_t_encode(c.reply, 0, sizeof c.reply, &cmd);
  lcm_subscribe(c.lcm, "BENCH_PING", on_ping, &c);
  while (lcm_handle_timeout(c.lcm, 3000) > 0) {
  }
  lcm_destroy(c.lcm);
  return 0;
}

pid_t spawn(const std::vector<std::string>& argv) {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> v;
    for (const std::string& s : argv) v.push_back(const_cast<char*>(s.c_str()));
    v.push_back(nullptr);
    execv(v[0], v.data());
    _exit(127);
  }
  return pid;
}

// Round trips in microseconds.
std::vector<double> ping_pong(const Args& a, const char* self) {
  pid_t child = spawn({self, "--pong", "--lcm-url", a.url});
  PingCtx c;
  c.lcm = lcm_create(a.url.c_str());
  lcm_subscribe(c.lcm, "BENCH_PONG", on_pong, &c);
  cosmos_robot_state_t st;
  std::memset(&st, 0, sizeof st);
  uint8_t buf[1024];
  const int len = cosmos_robot_state_t_encode(buf, 0, sizeof buf, &st);
  std::vector<double> rtt;
  for (int i = -200; i < a.pings; ++i) {  // the first 200 wait for the child and warm up
    c.got = false;
    const double t0 = simb::mono_now();
    lcm_publish(c.lcm, "BENCH_PING", buf, len);
    while (!c.got && simb::mono_now() - t0 < 0.05) lcm_handle_timeout(c.lcm, 50);
    if (c.got && i >= 0) rtt.push_back((simb::mono_now() - t0) * 1e6);
  }
  lcm_destroy(c.lcm);
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
  return rtt;
}

double json_number(const std::string& js, const std::string& key) {
  size_t at = js.find("\"" + key + "\":");
  return at == std::string::npos ? -1 : std::strtod(js.c_str() + at + key.size() + 3, nullptr);
}

// Where a closed-loop period's wall time went, us: stepping, publishing, waiting.
struct Split {
  double step, publish, wait;
};

// Closed loop: wall microseconds per control period as sim_bridge measured it.
double closed_loop_us(const Args& a, const char* gt_every, double* rtf, Split* split) {
  const std::string sum = "/tmp/sim_bench_" + std::to_string(getpid()) + ".json";
  pid_t cmd = spawn({NULL_CMD_EXE, "--lcm-url", a.url, "--prefix", "BENCH_"});
  char dur[32];
  std::snprintf(dur, sizeof dur, "%g", a.sim_s);
  pid_t sim = spawn({SIM_BRIDGE_EXE, "--lcm-url", a.url, "--prefix", "BENCH_", "--duration",
                     dur, "--model", a.model, "--summary", sum, "--quiet", "--gt-every",
                     gt_every});
  int st = 0;
  waitpid(sim, &st, 0);
  kill(cmd, SIGTERM);
  waitpid(cmd, nullptr, 0);
  std::ifstream f(sum);
  std::stringstream ss;
  ss << f.rdbuf();
  std::remove(sum.c_str());
  const std::string js = ss.str();
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || js.empty()) {
    std::fprintf(stderr, "sim_bench: closed-loop run failed\n");
    std::exit(4);
  }
  *rtf = json_number(js, "realtime_factor");
  const double n = json_number(js, "steps");
  *split = {json_number(js, "step_s") * 1e6 / n, json_number(js, "publish_s") * 1e6 / n,
            json_number(js, "wait_s") * 1e6 / n};
  return json_number(js, "wall_s") * 1e6 / n;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (k == "--pong") { a.pong = true; continue; }
    if (k == "--help" || k == "-h") {
      std::puts("usage: sim_bench [--lcm-url U] [--model F] [--steps N] [--pings N] [--sim-s S] [--rounds N]\n"
                "  (MuJoCo step cost, LCM ping-pong and sim_bridge lockstep rate; --pong is internal)");
      return 0;
    }
    if (!v) { std::fprintf(stderr, "sim_bench: unknown option or missing value: %s\n", k.c_str()); return 2; }
    if (k == "--lcm-url") a.url = v;
    else if (k == "--model") a.model = v;
    else if (k == "--steps") a.steps = std::max(1000, std::atoi(v));
    else if (k == "--pings") a.pings = std::max(100, std::atoi(v));
    else if (k == "--sim-s") a.sim_s = std::max(1.0, std::atof(v));
    else if (k == "--rounds") a.rounds = std::max(1, std::atoi(v));
    else { std::fprintf(stderr, "sim_bench: unknown option %s\n", k.c_str()); return 2; }
    ++i;
  }
  if (a.pong) return pong_main(a);

  // Interleaved rounds, so a burst of load elsewhere on the shared machine hits every
  // figure alike; medians of the rounds are reported, every round is printed.
  std::vector<double> steps, p50s, p99s, means, loops, rtfs, state_only;
  for (int r = 0; r < a.rounds; ++r) {
    steps.push_back(bare_step_us(a));
    std::vector<double> rtt = ping_pong(a, argv[0]);
    if (rtt.size() < 100) {
      std::fprintf(stderr, "sim_bench: ping-pong got only %zu replies on %s\n", rtt.size(),
                   a.url.c_str());
      return 3;
    }
    p50s.push_back(percentile(rtt, 0.5));
    p99s.push_back(percentile(rtt, 0.99));
    double mean = 0;
    for (double x : rtt) mean += x / rtt.size();
    means.push_back(mean);
    double rtf = 0, rtf2 = 0;
    Split sp, sp2;
    loops.push_back(closed_loop_us(a, "1", &rtf, &sp));
    rtfs.push_back(rtf);
    state_only.push_back(closed_loop_us(a, "0", &rtf2, &sp2));
    std::printf("round %d: step %.2f us, ping-pong p50 %.1f p99 %.1f mean %.1f us, closed loop "
                "%.1f us/period (%.2fx real time; step %.1f publish %.1f wait %.1f), ratio "
                "%.2f; without ground truth %.1f us/period\n", r + 1, steps.back(),
                p50s.back(), p99s.back(), mean, loops.back(), rtf, sp.step, sp.publish, sp.wait,
                loops.back() / (2 * steps.back() + p50s.back()), state_only.back());
  }
  double load[3] = {0, 0, 0};
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3) load[0] = -1;
    std::fclose(f);
  }
  const double step_us = percentile(steps, 0.5), p50 = percentile(p50s, 0.5);
  const double loop_us = percentile(loops, 0.5), mean = percentile(means, 0.5);
  const double budget = 2 * step_us + p50;  // one 1 ms period = 2 steps of 0.5 ms
  std::printf("medians of %d rounds (load average %.2f %.2f %.2f on %ld cores):\n", a.rounds,
              load[0], load[1], load[2], sysconf(_SC_NPROCESSORS_ONLN));
  std::printf("bare mj_step: %.2f us/step (%.0f steps/s, %d steps), %.2f us per 1 ms period\n",
              step_us, 1e6 / step_us, a.steps, 2 * step_us);
  std::printf("LCM ping-pong (udpm loopback, %d round trips): p50 %.1f us, p99 %.1f us, "
              "mean %.1f us\n", a.pings, p50, percentile(p99s, 0.5), mean);
  std::printf("lockstep closed loop (sim_bridge + null_cmd, %.0f s sim): %.1f us/period, "
              "%.2fx real time\n", a.sim_s, loop_us, percentile(rtfs, 0.5));
  std::printf("closed loop / (bare stepping + ping-pong p50) = %.1f / %.1f = %.2f "
              "(goal <= 1.20); with the mean round trip: %.2f\n",
              loop_us, budget, loop_us / budget, loop_us / (2 * step_us + mean));
  const double so = percentile(state_only, 0.5);
  std::printf("closed loop without ground truth (--gt-every 0): %.1f us/period, ratio %.2f\n",
              so, so / budget);
  return 0;
}
