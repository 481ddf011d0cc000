#include "renderer.hpp"
#include "scene_view.hpp"

#include "atomic_write.hpp"

#include <EGL/egl.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace simb {

int Renderer::wait_ffmpeg() {
  if (ffmpeg_) std::fclose(ffmpeg_);
  ffmpeg_ = nullptr;
  if (ffmpeg_pid_ < 0) return -1;
  int st = 0;
  while (waitpid(ffmpeg_pid_, &st, 0) < 0 && errno == EINTR) {
  }
  ffmpeg_pid_ = -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

Renderer::~Renderer() {
  // A video never closed (the run broke) is incomplete: it does not replace path_.
  if (ffmpeg_ && tmp_ != path_) {
    wait_ffmpeg();
    ::unlink(tmp_.c_str());
  }
  wait_ffmpeg();
  if (have_scene_) scene_view_free(&scn_, &con_);
  if (context_) eglDestroyContext(display_, context_);
  if (display_) eglTerminate(display_);
}

std::string Renderer::init_egl() {
  // Mesa's surfaceless platform needs no display server and no pbuffer.
  setenv("EGL_PLATFORM", "surfaceless", 0);
  EGLDisplay dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor))
    return "EGL: no display could be initialised (EGL_PLATFORM=surfaceless)";
  display_ = dpy;
  const EGLint attribs[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8,
                            EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8,
                            EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig cfg;
  EGLint n = 0;
  if (!eglChooseConfig(dpy, attribs, &cfg, 1, &n) || n < 1) {
    const EGLint any[] = {EGL_SURFACE_TYPE, EGL_DONT_CARE, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                          EGL_NONE};
    if (!eglChooseConfig(dpy, any, &cfg, 1, &n) || n < 1)
      return "EGL: no config with EGL_OPENGL_BIT";
  }
  if (!eglBindAPI(EGL_OPENGL_API)) return "EGL: eglBindAPI(EGL_OPENGL_API) failed";
  EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) return "EGL: eglCreateContext failed";
  context_ = ctx;
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
    return "EGL: eglMakeCurrent without a surface failed";
  return "";
}

// A printf pattern (image sequence) if the file name, not the directory, holds a '%'.
static bool is_pattern(const std::string& p) {
  const size_t slash = p.rfind('/');
  return p.find('%', slash == std::string::npos ? 0 : slash + 1) != std::string::npos;
}

std::string Renderer::open(const mjModel* m, const std::string& path, int w, int h,
                           double fps) {
  const size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash + 1);
  if (access(dir.c_str(), W_OK) != 0) return "cannot write into directory '" + dir + "'";
  std::string err = init_egl();
  if (!err.empty()) return err;
  scene_view_make(m, &scn_, &cam_, &opt_, &con_);
  have_scene_ = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) return "mjr: no offscreen buffer";
  // The frame is capped by the model's offscreen buffer (visual/global offwidth/height).
  rect_ = {0, 0, std::min(w, con_.offWidth), std::min(h, con_.offHeight)};
  rect_.width -= rect_.width % 2;  // yuv420p wants even sizes
  rect_.height -= rect_.height % 2;
  rgb_.resize(3 * rect_.width * rect_.height);
  flipped_.resize(rgb_.size());
  path_ = path;
  tmp_ = path;
  if (!is_pattern(path)) {  // write beside the target, keep the extension for ffmpeg
    size_t slash = path.rfind('/');
    size_t at = slash == std::string::npos ? 0 : slash + 1;
    tmp_.insert(at, ".tmp.");
  }
  // ffmpeg gets an argv (posix_spawnp, no shell), so any path works, quotes and $(...)
  // included. "file:" stops ffmpeg reading "x:" as a protocol or "-x" as an option; an
  // image pattern keeps its name (image2 expands it), made "./-..." if it starts with '-'.
  char size[32], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", rect_.width, rect_.height);
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {"ffmpeg", "-loglevel", "error", "-y", "-f", "rawvideo",
                                   "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "-"};
  if (!is_pattern(path)) {
    for (const char* a : {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", "veryfast"})
      args.push_back(a);
    args.push_back("file:" + tmp_);
  } else {
    args.push_back(tmp_[0] == '-' ? "./" + tmp_ : tmp_);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return "cannot start ffmpeg: pipe failed";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);  // dup2 clears O_CLOEXEC on fd 0
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "ffmpeg", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    return std::string("cannot start ffmpeg: ") + std::strerror(rc);
  }
  ffmpeg_pid_ = pid;
  ffmpeg_ = fdopen(fds[1], "w");
  if (!ffmpeg_) {
    ::close(fds[1]);
    wait_ffmpeg();
    return "cannot start ffmpeg: fdopen failed";
  }
  return "";
}

std::string Renderer::frame(const mjModel* m, mjData* d) {
  mjv_updateScene(m, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  mjr_render(rect_, &scn_, &con_);
  mjr_readPixels(rgb_.data(), nullptr, rect_, &con_);
  // OpenGL's rows run bottom-up.
  const size_t row = 3 * rect_.width;
  for (int y = 0; y < rect_.height; ++y)
    std::memcpy(&flipped_[y * row], &rgb_[(rect_.height - 1 - y) * row], row);
  if (std::fwrite(flipped_.data(), 1, flipped_.size(), ffmpeg_) != flipped_.size())
    return "ffmpeg stopped accepting frames";
  return "";
}

std::string Renderer::close() {
  if (!ffmpeg_) return "";
  const int rc = wait_ffmpeg();
  const bool single_file = tmp_ != path_;  // an image sequence is ffmpeg's own files
  if (rc != 0) {
    if (single_file) ::unlink(tmp_.c_str());
    return "ffmpeg failed writing '" + path_ + "'";
  }
  if (!single_file) return "";
  const std::string err = cosmos::commit_file_atomic(tmp_, path_);
  return err.empty() ? "" : "video: " + err;
}

}  // namespace simb
