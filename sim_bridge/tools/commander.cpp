#include "commander.hpp"
#include "lcm_quiet.hpp"

#include <lcm/lcm.h>
#include <signal.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace simb {
namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Ctx {
  lcm_t* lcm;
  std::string ch_cmd;
  CommandFn fn;
  void* user;
  bool seen = false;
  long long bad = 0;
  cosmos_robot_state_t state;
  cosmos_joint_cmd_t cmd;
  uint8_t buf[1024];
};

void on_state(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  Ctx* c = static_cast<Ctx*>(user);
  const int n = rbuf->data_size > INT_MAX ? -1 : static_cast<int>(rbuf->data_size);
  if (n < 0 || cosmos_robot_state_t_decode(rbuf->data, 0, n, &c->state) != n) {
    ++c->bad;
    return;
  }
  c->seen = true;
  std::memset(&c->cmd, 0, sizeof c->cmd);
  c->cmd.seq = c->state.seq;
  c->cmd.utime = c->state.utime;
  c->fn(c->state, &c->cmd, c->user);
  int len = cosmos_joint_cmd_t_encode(c->buf, 0, sizeof c->buf, &c->cmd);
  if (len > 0) lcm_publish(c->lcm, c->ch_cmd.c_str(), c->buf, len);
}

}  // namespace

std::string parse_commander_options(int argc, char** argv, CommanderOptions* o,
                                    int* rest_argc, char** rest_argv) {
  int r = 0;
  rest_argv[r++] = argv[0];
  for (int i = 1; i < argc; ++i) {
    const bool has_val = i + 1 < argc;
    if (!std::strcmp(argv[i], "--lcm-url") && has_val) o->lcm_url = argv[++i];
    else if (!std::strcmp(argv[i], "--prefix") && has_val) o->prefix = argv[++i];
    else if (!std::strcmp(argv[i], "--idle-exit-ms") && has_val) {
      char* end = nullptr;
      long v = std::strtol(argv[++i], &end, 10);
      if (*end || v < 0) return std::string("bad value for --idle-exit-ms: ") + argv[i];
      o->idle_exit_ms = static_cast<int>(v);
    } else {
      rest_argv[r++] = argv[i];
    }
  }
  *rest_argc = r;
  return "";
}

int run_commander(const char* name, const CommanderOptions& o, CommandFn fn, void* user) {
  static Ctx ctx;  // holds the encode buffer: answering never allocates
  std::string said;
  ctx.lcm = create_lcm_quietly(o.lcm_url, &said);
  if (!ctx.lcm) {
    std::fprintf(stderr, "%s: cannot open LCM at '%s': %s\n", name, o.lcm_url.c_str(),
                 said.c_str());
    return 2;
  }
  ctx.ch_cmd = o.prefix + "CMD";
  ctx.fn = fn;
  ctx.user = user;
  lcm_subscription_t* sub =
      lcm_subscribe(ctx.lcm, (o.prefix + "STATE").c_str(), on_state, &ctx);
  lcm_subscription_set_queue_capacity(sub, 1000);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  int idle_ms = 0;
  while (!g_stop) {
    int rc = lcm_handle_timeout(ctx.lcm, 100);
    if (rc < 0 && g_stop) break;  // interrupted by the signal that stops us
    if (rc < 0) {
      std::fprintf(stderr, "%s: lcm_handle failed\n", name);
      lcm_destroy(ctx.lcm);
      return 4;
    }
    idle_ms = rc > 0 ? 0 : idle_ms + 100;
    if (ctx.seen && o.idle_exit_ms > 0 && idle_ms >= o.idle_exit_ms) break;
  }
  if (ctx.bad) std::fprintf(stderr, "%s: %lld undecodable states ignored\n", name, ctx.bad);
  lcm_destroy(ctx.lcm);
  return 0;
}

}  // namespace simb
