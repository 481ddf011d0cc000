// An on-screen viewer window (GLFW, needs a display) showing mjData from the model's
// "track" camera, paced to real time: the playback side of lcmlog_replay --view.
#pragma once
#include <mujoco/mujoco.h>

#include <string>

namespace simb {

class Window {
 public:
  Window() = default;
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  // Opens a w x h window; "" or a one-line error (no display, no OpenGL).
  std::string open(const mjModel* m, int w, int h, double fps, const char* title);
  // Waits until this frame's time (one 1/fps after the last), draws it and handles events.
  // Returns false once the window was closed (or Esc pressed).
  bool frame(const mjModel* m, mjData* d);

 private:
  void* win_ = nullptr;  // GLFWwindow
  bool have_scene_ = false;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption opt_;
  mjrContext con_;
  double period_ = 0, next_ = 0;
};

}  // namespace simb
