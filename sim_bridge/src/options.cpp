#include "options.hpp"

#include <limits.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#ifndef COSMOS_DEFAULT_MODEL
#define COSMOS_DEFAULT_MODEL "models/cosmos.xml"
#endif
#ifndef COSMOS_INSTALLED_MODEL
#define COSMOS_INSTALLED_MODEL "../share/cosmos/models/cosmos.xml"
#endif

namespace simb {

bool to_double(const char* s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s, &end);
  return end != s && *end == '\0' && std::isfinite(*v);
}

bool to_size(const char* s, int* w, int* h) {
  char extra;
  return std::sscanf(s, "%dx%d%c", w, h, &extra) == 2 && *w >= 16 && *h >= 16 && *w <= 4096 &&
         *h <= 4096;
}

namespace {

bool to_int(const char* s, int* v) {
  double d;
  if (!to_double(s, &d) || d != std::floor(d) || std::fabs(d) > 1e9) return false;
  *v = static_cast<int>(d);
  return true;
}

// "t,fx,fy,fz,duration"
bool to_push(const char* s, Push* p) {
  char extra;
  int n = std::sscanf(s, "%lf,%lf,%lf,%lf,%lf%c", &p->t_start, &p->force[0], &p->force[1],
                      &p->force[2], &p->duration, &extra);
  return n == 5 && p->t_start >= 0 && p->t_start <= 1e6 && p->duration > 0 &&
         p->duration <= 1e3 && std::fabs(p->force[0]) <= 1e4 && std::fabs(p->force[1]) <= 1e4 &&
         std::fabs(p->force[2]) <= 1e4;  // NaN fails every comparison
}

std::string bad(const char* opt, const char* val) {
  return std::string("bad value for ") + opt + ": '" + val + "'";
}

// The folder of the running executable ("" if /proc cannot say).
std::string exe_dir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  buf[n] = '\0';
  const std::string p(buf);
  return p.substr(0, p.rfind('/'));
}

}  // namespace

std::string default_model_path() {
  const std::string rel = COSMOS_INSTALLED_MODEL;
  const std::string dir = exe_dir();
  if (rel[0] == '/' || !dir.empty()) {
    char real[PATH_MAX];
    const std::string installed = rel[0] == '/' ? rel : dir + "/" + rel;
    if (realpath(installed.c_str(), real) && access(real, R_OK) == 0) return real;
  }
  return COSMOS_DEFAULT_MODEL;
}

std::string usage() {
  return "usage: sim_bridge [options]\n"
         "  --model FILE          MJCF model (default: " + default_model_path() + ")\n"
         "  --lcm-url URL         default udpm://239.255.76.67:7667?ttl=0\n"
         "  --prefix P            channel prefix (default COSMOS_, <= 32 characters)\n"
         "  --duration S          sim seconds to run (default 0 = until SIGINT/SIGTERM)\n"
         "  --rate HZ             control rate (default 1000)\n"
         "  --realtime            wall-clock paced (default: lockstep)\n"
         "  --timeout-ms N        lockstep: error out after N ms without a command (2000)\n"
         "  --cmd-timeout-ms N    real time: damping fallback after N ms without one (20)\n"
         "  --latency-ms N        apply each command N ms (rounded to periods) late\n"
         "  --slope DEG           floor tilt about y, + = uphill along +x\n"
         "  --mass-scale S        scale every body's mass and inertia\n"
         "  --push t,fx,fy,fz,d   force (N, world) on the torso from t for d seconds; repeatable\n"
         "                        (0 <= t <= 1e6, |f| <= 1e4 N, 0 < d <= 1000)\n"
         "Every value is range-checked: a bad one gives one line and exit 2.\n"
         "  --gyro-noise S --accel-noise S --enc-noise S --encvel-noise S   noise std devs\n"
         "  --seed N              noise seed (default 1)\n"
         "  --video FILE          render headless (EGL) to FILE (.mp4, or pattern %04d.png)\n"
         "  --video-fps F         default 30    --video-size WxH  default 640x480\n"
         "  --gt-every N          ground truth every N periods (default 1; 0 = never)\n"
         "  --safe-kd KD          damping gain of the safe command (default 2, <= 100)\n"
         "  --summary FILE        write the exit summary as JSON (atomically)\n"
         "  --quiet               no summary line on stdout\n"
         "  --lcm-any-source      no source filter on the LCM sockets (only on a host that is\n"
         "                        isolated itself)\n"
         "  --motors lcm|can      joint commands from LCM CMD (default) or as MIT-mode CAN\n"
         "                        motors ids 1..10 (lockstep only; STATE still carries IMU, F/T)\n"
         "  --can-if LIST         CAN interfaces to answer on, e.g. vcan0,vcan1,vcan2,vcan3\n";
}

std::string parse_options(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h")) return "--help";
    if (!std::strcmp(a, "--realtime")) { o->realtime = true; continue; }
    if (!std::strcmp(a, "--quiet")) { o->quiet = true; continue; }
    if (!std::strcmp(a, "--lcm-any-source")) { o->lcm_any_source = true; continue; }
    if (i + 1 >= argc) return std::string("unknown option or missing value: ") + a;
    const char* v = argv[++i];
    int n = 0;
    bool ok = true;
    if (!std::strcmp(a, "--model")) o->model = v;
    else if (!std::strcmp(a, "--lcm-url")) o->lcm_url = v;
    else if (!std::strcmp(a, "--prefix")) { o->prefix = v; ok = o->prefix.size() <= kMaxPrefix; }
    else if (!std::strcmp(a, "--video")) o->video = v;
    else if (!std::strcmp(a, "--summary")) o->summary = v;
    else if (!std::strcmp(a, "--duration")) ok = to_double(v, &o->duration) && o->duration >= 0 && o->duration <= 1e6;
    else if (!std::strcmp(a, "--rate")) ok = to_double(v, &o->rate_hz) && o->rate_hz >= 1 && o->rate_hz <= 20000;
    else if (!std::strcmp(a, "--slope")) ok = to_double(v, &o->slope_deg) && std::fabs(o->slope_deg) <= 30;
    else if (!std::strcmp(a, "--mass-scale")) ok = to_double(v, &o->mass_scale) && o->mass_scale > 0.1 && o->mass_scale < 10;
    else if (!std::strcmp(a, "--timeout-ms")) ok = to_int(v, &o->timeout_ms) && o->timeout_ms > 0 && o->timeout_ms <= 3600000;
    else if (!std::strcmp(a, "--cmd-timeout-ms")) ok = to_int(v, &o->cmd_timeout_ms) && o->cmd_timeout_ms > 0 && o->cmd_timeout_ms <= 10000;
    else if (!std::strcmp(a, "--latency-ms")) ok = to_double(v, &o->latency_ms) && o->latency_ms >= 0 && o->latency_ms <= 1000;
    else if (!std::strcmp(a, "--gyro-noise")) ok = to_double(v, &o->gyro_noise) && o->gyro_noise >= 0 && o->gyro_noise <= 10;
    else if (!std::strcmp(a, "--accel-noise")) ok = to_double(v, &o->accel_noise) && o->accel_noise >= 0 && o->accel_noise <= 10;
    else if (!std::strcmp(a, "--enc-noise")) ok = to_double(v, &o->enc_noise) && o->enc_noise >= 0 && o->enc_noise <= 10;
    else if (!std::strcmp(a, "--encvel-noise")) ok = to_double(v, &o->encvel_noise) && o->encvel_noise >= 0 && o->encvel_noise <= 10;
    else if (!std::strcmp(a, "--seed")) { ok = to_int(v, &n) && n >= 0; o->seed = static_cast<unsigned long long>(n); }
    else if (!std::strcmp(a, "--video-fps")) ok = to_double(v, &o->video_fps) && o->video_fps >= 1 && o->video_fps <= 240;
    else if (!std::strcmp(a, "--video-size")) ok = to_size(v, &o->video_w, &o->video_h);
    else if (!std::strcmp(a, "--gt-every")) ok = to_int(v, &o->gt_every) && o->gt_every >= 0 && o->gt_every <= 1000000;
    else if (!std::strcmp(a, "--safe-kd")) ok = to_double(v, &o->safe_kd) && o->safe_kd >= 0 && o->safe_kd <= kMaxSafeKd;
    else if (!std::strcmp(a, "--motors")) { o->motors = v; ok = o->motors == "lcm" || o->motors == "can"; }
    else if (!std::strcmp(a, "--can-if")) o->can_if = v;
    else if (!std::strcmp(a, "--push")) { Push p; ok = to_push(v, &p); if (ok) o->pushes.push_back(p); }
    else return std::string("unknown option: ") + a;
    if (!ok) return bad(a, v);
  }
  if (o->motors == "can" && (o->can_if.empty() || o->realtime))
    return "--motors can needs --can-if LIST and lockstep (no --realtime)";
  if (o->motors != "can" && !o->can_if.empty()) return "--can-if needs --motors can";
  o->latency_periods = static_cast<int>(std::lround(o->latency_ms * 1e-3 * o->rate_hz));
  return "";
}

}  // namespace simb
