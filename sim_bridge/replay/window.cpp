#include "window.hpp"

#include <GLFW/glfw3.h>

#include "scene_view.hpp"

namespace simb {

Window::~Window() {
  if (have_scene_) scene_view_free(&scn_, &con_);
  if (win_) glfwDestroyWindow(static_cast<GLFWwindow*>(win_));
  glfwTerminate();
}

std::string Window::open(const mjModel* m, int w, int h, double fps, const char* title) {
  if (!glfwInit()) return "no display for the viewer window (GLFW could not initialise; DISPLAY unset?)";
  GLFWwindow* win = glfwCreateWindow(w, h, title, nullptr, nullptr);
  if (!win) return "GLFW could not open an OpenGL window";
  win_ = win;
  glfwMakeContextCurrent(win);
  glfwSwapInterval(0);
  scene_view_make(m, &scn_, &cam_, &opt_, &con_);
  have_scene_ = true;
  period_ = 1.0 / fps;
  next_ = glfwGetTime();
  return "";
}

bool Window::frame(const mjModel* m, mjData* d) {
  GLFWwindow* win = static_cast<GLFWwindow*>(win_);
  if (glfwWindowShouldClose(win) || glfwGetKey(win, GLFW_KEY_ESCAPE) == GLFW_PRESS) return false;
  while (glfwGetTime() < next_) glfwWaitEventsTimeout(next_ - glfwGetTime());
  next_ += period_;
  mjrRect rect = {0, 0, 0, 0};
  glfwGetFramebufferSize(win, &rect.width, &rect.height);
  mjv_updateScene(m, d, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  mjr_render(rect, &scn_, &con_);
  glfwSwapBuffers(win);
  glfwPollEvents();
  return true;
}

}  // namespace simb
