#include "player.hpp"

#include "options.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace simb {

VideoOptions default_video_options(double fps) {
  VideoOptions o;
  o.model = default_model_path();
  o.fps = fps;
  return o;
}

bool parse_video_option(int argc, char** argv, int* i, VideoOptions* o) {
  const char* a = argv[*i];
  if (!std::strcmp(a, "--view")) {
    o->view = true;
    return true;
  }
  if (*i + 1 >= argc) return false;
  const char* v = argv[*i + 1];
  if (!std::strcmp(a, "--out")) o->out = v;
  else if (!std::strcmp(a, "--model")) o->model = v;
  else if (!std::strcmp(a, "--fps")) o->fps = std::atof(v);
  else if (!std::strcmp(a, "--size")) {
    if (std::sscanf(v, "%dx%d", &o->w, &o->h) != 2) o->w = 0;
  } else {
    return false;
  }
  ++*i;
  return true;
}

std::string check_video_options(const VideoOptions& o) {
  if (o.out.empty() == !o.view) return "give one of --out FILE and --view";
  if (!(o.fps > 0 && o.fps <= 1000)) return "--fps must be in (0, 1000]";
  if (o.w < 16 || o.h < 16) return "--size must be WxH, at least 16x16";
  return "";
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
