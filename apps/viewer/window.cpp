#include "viewer/window.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <strata/core/scene.hpp>
#include <strata/vk/vk_check.hpp>

namespace strata::viewer {
namespace {

std::string& last_glfw_error() {
  static std::string message;
  return message;
}

void on_glfw_error(int, const char* description) { last_glfw_error() = description ? description : "unknown"; }

bool set(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr && value[0] != '\0';
}

[[noreturn]] void no_display(const std::string& why) {
  throw InputError("view: no display (" + why +
                   "); to run headless, start it under Xvfb: xvfb-run -a strata view --frames N --screenshot out.png");
}

}  // namespace

Window::Window(int width, int height, const std::string& title) {
  if (!set("DISPLAY") && !set("WAYLAND_DISPLAY")) no_display("DISPLAY and WAYLAND_DISPLAY are unset");
  glfwSetErrorCallback(on_glfw_error);
  if (glfwInit() != GLFW_TRUE) no_display("GLFW could not open one: " + last_glfw_error());
  if (glfwVulkanSupported() != GLFW_TRUE) {
    glfwTerminate();
    throw std::runtime_error("view: GLFW finds no Vulkan loader (Debian: libvulkan1)");
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    glfwTerminate();
    throw std::runtime_error("view: cannot create a window: " + last_glfw_error());
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetCursorPosCallback(window_, on_cursor);
  glfwSetScrollCallback(window_, on_scroll);
  glfwSetCharCallback(window_, on_char);
  glfwSetKeyCallback(window_, on_key);
  glfwSetFramebufferSizeCallback(window_, on_framebuffer_size);
  glfwSetWindowIconifyCallback(window_, on_iconify);
}

Window::~Window() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

std::vector<std::string> Window::required_instance_extensions() {
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (names == nullptr) throw std::runtime_error("view: GLFW cannot present with Vulkan: " + last_glfw_error());
  return std::vector<std::string>(names, names + count);
}

vk::Surface Window::create_surface(const vk::Instance& instance) const {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  STRATA_VK(glfwCreateWindowSurface(instance.get(), window_, nullptr, &surface));
  return vk::Surface(instance.get(), surface);
}

bool Window::should_close() const { return glfwWindowShouldClose(window_) == GLFW_TRUE; }

InputEvents Window::poll(bool wait) {
  if (wait)
    glfwWaitEvents();
  else
    glfwPollEvents();
  InputEvents events = std::move(pending_);
  pending_ = {};
  return events;
}

VkExtent2D Window::framebuffer_size() const {
  if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED) == GLFW_TRUE) return {0, 0};
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  return {uint32_t(std::max(width, 0)), uint32_t(std::max(height, 0))};
}

void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

void Window::on_cursor(GLFWwindow* window, double x, double y) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(window));
  const glm::dvec2 now(x, y);
  const glm::dvec2 moved = self->cursor_known_ ? now - self->cursor_ : glm::dvec2(0.0);
  self->cursor_ = now;
  self->cursor_known_ = true;
  if (self->pointer_taken_) return;
  const bool shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                     glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  const bool ctrl = glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                    glfwGetKey(window, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
  if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS && shift)
    self->pending_.cut += moved.y;
  else if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS && ctrl)
    self->pending_.window_level += moved;
  else if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
    self->pending_.orbit += moved;
  else if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS ||
           glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS)
    self->pending_.pan += moved;
}

void Window::on_scroll(GLFWwindow* window, double, double dy) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(window));
  if (!self->pointer_taken_) self->pending_.zoom += dy;
}

void Window::on_char(GLFWwindow* window, unsigned codepoint) {
  static_cast<Window*>(glfwGetWindowUserPointer(window))->pending_.typed.push_back(codepoint);
}

void Window::on_framebuffer_size(GLFWwindow* window, int, int) {
  static_cast<Window*>(glfwGetWindowUserPointer(window))->pending_.resized = true;
}

void Window::on_iconify(GLFWwindow* window, int) {
  static_cast<Window*>(glfwGetWindowUserPointer(window))->pending_.resized = true;
}

void Window::on_key(GLFWwindow* window, int key, int, int action, int) {
  if (key == GLFW_KEY_ESCAPE && action == GLFW_PRESS) glfwSetWindowShouldClose(window, GLFW_TRUE);
}

}  // namespace strata::viewer
