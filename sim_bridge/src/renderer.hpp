// Headless rendering through Mesa's surfaceless EGL into an offscreen MuJoCo buffer,
// frames piped to ffmpeg. Only reads mjData, so rendering never changes the simulation.
#pragma once
#include <mujoco/mujoco.h>

#include <cstdio>
#include <string>
#include <vector>

namespace simb {

class Renderer {
 public:
  Renderer() = default;
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Creates the GL context and starts ffmpeg writing `path` (.mp4 or an image pattern).
  // Returns "" or a one-line error.
  std::string open(const mjModel* m, const std::string& path, int w, int h, double fps);
  // Renders the current state from the tracking camera and sends the frame to ffmpeg.
  std::string frame(const mjModel* m, mjData* d);
  // Ends the stream; on success the output file is synced and renamed into place
  // (cosmos::commit_file_atomic). A failed stream, or one never closed (the destructor),
  // removes its temporary file and leaves `path` as it was. Returns "" or a one-line error.
  std::string close();

 private:
  std::string init_egl();
  void* display_ = nullptr;
  void* context_ = nullptr;
  bool have_scene_ = false;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption opt_;
  mjrContext con_;
  mjrRect rect_ = {0, 0, 0, 0};
  std::vector<unsigned char> rgb_, flipped_;
  FILE* ffmpeg_ = nullptr;  // the write end of ffmpeg's stdin
  int ffmpeg_pid_ = -1;      // started with posix_spawnp and an argv: no shell
  int wait_ffmpeg();         // closes the pipe, reaps ffmpeg; its exit status or -1
  std::string path_, tmp_;
};

}  // namespace simb
