// What lcmlog_replay and gait_video share: their video options and a Player that loads the
// model, sets each pose (pose.hpp) and renders it with sim_bridge's Renderer.
#pragma once
#include <mujoco/mujoco.h>

#include <string>

#include "pose.hpp"
#include "renderer.hpp"
#include "window.hpp"

namespace simb {

struct VideoOptions {
  std::string out;
  std::string model;  // default: models/cosmos.xml
  double fps = 30;
  int w = 640, h = 480;
  bool view = false;  // --view: a window on the display, in real time, instead of a file
};
VideoOptions default_video_options(double fps);
// If argv[*i] is --out, --model, --fps, --size (with a value) or --view, consumes it and
// returns true; a bad --size makes check_video_options fail.
bool parse_video_option(int argc, char** argv, int* i, VideoOptions* o);
// "" or what is wrong with the options.
std::string check_video_options(const VideoOptions& o);
// Frames covering [0, span] s at fps: floor(span * fps) + 1.
long frame_count(double span, double fps);

class Player {
 public:
  Player() = default;
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;
  // Loads o.model and starts the video at `path` (or, with o.view, opens the window);
  // "" or a one-line error.
  std::string open(const VideoOptions& o, const std::string& path);
  void set_slope(double slope);
  double slope() const { return pm_.slope; }
  // Sets the pose, then renders one frame; "" or an error ("closed": the window was).
  std::string show(const double pos[3], const double quat[4], const double q[10]);
  std::string show_paper(const double q16[16]);
  bool viewing() const { return view_; }
  std::string close();

 private:
  std::string render();
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  PoseMap pm_;
  Renderer r_;
  Window win_;
  bool view_ = false;
};

}  // namespace simb
