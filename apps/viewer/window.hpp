#pragma once
// The viewer's window (GLFW, no client API: Vulkan presents into it) and the input gathered between
// two frames. Only this file, window.cpp and the overlay (which hands handle() to ImGui's GLFW
// backend) know GLFW.
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include <strata/vk/instance.hpp>
#include <strata/vk/swapchain.hpp>

struct GLFWwindow;

namespace strata::viewer {

// What happened since the last poll: drags are summed in pixels, the wheel in steps, and typed
// characters (layout-independent, so '[' is '[' on any keyboard) kept in order.
struct InputEvents {
  glm::dvec2 orbit{0.0};  // left button
  glm::dvec2 pan{0.0};    // right or middle button
  double zoom = 0.0;      // wheel steps, positive away from the user
  double cut = 0.0;       // shift and left button, pixels down: the cut plane deeper
  glm::dvec2 window_level{0.0};  // ctrl and left button: x the window's width, y its level
  std::vector<unsigned> typed;
  bool resized = false;   // the framebuffer changed size (or the window was minimized or restored)
  bool any() const {
    return orbit != glm::dvec2(0.0) || pan != glm::dvec2(0.0) || zoom != 0.0 || cut != 0.0 ||
           window_level != glm::dvec2(0.0) || !typed.empty() || resized;
  }
};

class Window {
 public:
  // Throws InputError with how to run headless when there is no display (no DISPLAY or
  // WAYLAND_DISPLAY, or GLFW cannot open one), std::runtime_error when GLFW finds no Vulkan loader.
  Window(int width, int height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  // VK_KHR_surface and the platform's surface extension, as GLFW asks for them.
  static std::vector<std::string> required_instance_extensions();
  vk::Surface create_surface(const vk::Instance& instance) const;

  bool should_close() const;
  // Gathers input; with `wait`, sleeps until something happens (nothing to refine, nothing moving).
  InputEvents poll(bool wait);
  // In pixels; 0 x 0 while the window is minimized (GLFW on X11 reports the size it had), when there is
  // nothing to draw into.
  VkExtent2D framebuffer_size() const;
  void set_title(const std::string& title);
  // While the overlay has the pointer, drags and the wheel are its own: none is gathered here.
  void set_pointer_taken(bool taken) { pointer_taken_ = taken; }
  GLFWwindow* handle() const { return window_; }

 private:
  static void on_cursor(GLFWwindow* window, double x, double y);
  static void on_scroll(GLFWwindow* window, double dx, double dy);
  static void on_char(GLFWwindow* window, unsigned codepoint);
  static void on_key(GLFWwindow* window, int key, int scancode, int action, int mods);
  static void on_framebuffer_size(GLFWwindow* window, int width, int height);
  static void on_iconify(GLFWwindow* window, int iconified);

  GLFWwindow* window_ = nullptr;
  InputEvents pending_;
  glm::dvec2 cursor_{0.0};
  bool cursor_known_ = false;
  bool pointer_taken_ = false;
};

}  // namespace strata::viewer
