// What lcmlog_replay and gait_video share: their video options and a Player that loads the
// model, sets each pose (pose.hpp) and renders it with sim_bridge's Renderer.
#pragma once
#include <mujoco/mujoco.h>

#include <functional>
#include <string>
#include <vector>

#include "pose.hpp"
#include "renderer.hpp"
#include "window.hpp"

namespace simb {

struct VideoOptions {
  std::string out;
  std::string model;  // default: default_model_path() (options.hpp)
  double fps = 30;
  int w = 640, h = 480;
  bool view = false;  // --view: a window on the display, in real time, instead of a file
};

// The replay tools' one argument form, options in any order:
//   TOOL INPUT (--out PATH | --view) [--model FILE] [--fps F] [--size WxH] [TOOL OPTIONS]
// A tool option: its name, whether it takes a value, and what to do with it (the value,
// nullptr for a flag; false: a bad value).
struct ToolOption {
  const char* name;
  bool takes_value;
  std::function<bool(const char* value)> set;
};
// Fills *input (the one positional argument, named input_name in errors) and *o, from
// the defaults (fps default_fps, the default model). Returns "" on success, "--help" if
// help was asked, or a one-line error: an unknown option or missing value, a bad value,
// no INPUT or no --out/--view.
std::string parse_video_args(int argc, char** argv, double default_fps,
                             const std::vector<ToolOption>& tool, const char* input_name,
                             std::string* input, VideoOptions* o);
// The --help lines of --view, --model, --fps and --size (the model as resolved).
std::string video_options_usage(double default_fps);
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
