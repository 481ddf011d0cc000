#include "player.hpp"

#include "options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace simb {

namespace {

// A shared option with its value v: true if it was one (*bad set if v does not fit).
bool shared_option(const char* a, const char* v, VideoOptions* o, bool* bad) {
  if (!std::strcmp(a, "--out")) o->out = v;
  else if (!std::strcmp(a, "--model")) o->model = v;
  else if (!std::strcmp(a, "--fps")) *bad = !(to_double(v, &o->fps) && o->fps > 0 && o->fps <= 1000);
  else if (!std::strcmp(a, "--size")) *bad = !to_size(v, &o->w, &o->h);
  else return false;
  return true;
}

}  // namespace

std::string parse_video_args(int argc, char** argv, double default_fps,
                             const std::vector<ToolOption>& tool, const char* input_name,
                             std::string* input, VideoOptions* o) {
  *o = VideoOptions{};
  o->model = default_model_path();
  o->fps = default_fps;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (!std::strcmp(a, "--help") || !std::strcmp(a, "-h")) return "--help";
  }
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (!std::strcmp(a, "--view")) { o->view = true; continue; }
    const ToolOption* t = nullptr;
    for (const ToolOption& c : tool)
      if (!std::strcmp(a, c.name)) t = &c;
    if (t && !t->takes_value) {
      if (!t->set(nullptr)) return std::string("bad use of ") + a;
      continue;
    }
    if (a[0] != '-') {
      if (!input->empty()) return std::string("more than one ") + input_name + ": '" + a + "'";
      *input = a;
      continue;
    }
    if (i + 1 >= argc) return std::string("unknown option or missing value: ") + a;
    const char* v = argv[++i];
    bool bad = false;
    if (!t && !shared_option(a, v, o, &bad)) return std::string("unknown option: ") + a;
    if (t) bad = !t->set(v);
    if (bad) return std::string("bad value for ") + a + ": '" + v + "'";
  }
  if (input->empty()) return std::string(input_name) + " is missing";
  if (o->out.empty() == !o->view) return "give one of --out and --view";
  return "";
}

std::string video_options_usage(double default_fps) {
  char fps[64];
  std::snprintf(fps, sizeof fps, "%g", default_fps);
  return std::string(
             "  --view           instead of --out, play it in a window on the display, in real\n"
             "                   time (Esc: stop)\n"
             "  --model FILE     MJCF with the free-jointed torso (default: ") +
         default_model_path() + ")\n  --fps F          frames per second of the motion's own time (the run's simulation "
         "time,\n                   the gait's time), in (0, 1000] (default " + fps + ")\n"
         "  --size WxH       16..4096 pixels each (default 640x480)\n";
}

long frame_count(double span, double fps) {
  return static_cast<long>(std::floor(span * fps + 1e-9)) + 1;
}

Player::~Player() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

std::string Player::open(const VideoOptions& o, const std::string& path) {
  char err[1000] = "";
  m_ = mj_loadXML(o.model.c_str(), nullptr, err, sizeof err);
  if (!m_) return "cannot load model '" + o.model + "': " + err;
  d_ = mj_makeData(m_);
  std::string e = pose_map(m_, &pm_);
  view_ = o.view;
  if (e.empty()) e = view_ ? win_.open(m_, o.w, o.h, o.fps, path.c_str()) : r_.open(m_, path, o.w, o.h, o.fps);
  return e;
}

void Player::set_slope(double slope) { set_floor_slope(m_, &pm_, slope); }

std::string Player::show(const double pos[3], const double quat[4], const double q[10]) {
  set_pose(m_, d_, pm_, pos, quat, q);
  return render();
}

std::string Player::show_paper(const double q16[16]) {
  set_pose_paper(m_, d_, pm_, q16);
  return render();
}

std::string Player::render() {
  if (!view_) return r_.frame(m_, d_);
  return win_.frame(m_, d_) ? "" : "closed";
}

std::string Player::close() { return view_ ? "" : r_.close(); }

}  // namespace simb
