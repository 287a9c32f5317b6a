#pragma once
// The overlay: Dear ImGui (Debian's libimgui-dev, its GLFW and Vulkan backends) drawn over the volume
// in the swapchain image, in a render pass of its own after the presenter's copy (OverlayPass). It
// shows the frame's statistics and the window and level, with sliders for them and for the stereo
// eye separation and convergence. Only overlay.cpp knows ImGui.
//
// Owns: the ImGui context and its backends' objects (pipeline, font image, vertex buffers), a
// descriptor pool, a render pass for the swapchain's format, and a view and framebuffer per swapchain
// image (made again with the swapchain). Borrows the window, device and presenter, which must outlive
// it; it registers itself with the presenter and withdraws (after a queue wait) when destroyed. One
// thread: the frame loop's.
#include <optional>
#include <string>
#include <vector>

#include <strata/vk/device.hpp>
#include <strata/vk/instance.hpp>
#include <strata/vk/vk_owner.hpp>
#include "viewer/presenter.hpp"
#include "viewer/window.hpp"
#include "viewer/window_level.hpp"

namespace strata::viewer {

struct OverlayStats {
  double frame_ms = 0.0;
  double samples_per_second = 0.0;  // of the last frame rendered (0: none yet)
  int bricks_drawn = 0, bricks_uploaded = 0, bricks = 0;  // ViewRenderer's counts
  std::string view;  // the stereo mode and step, as the title says them
};

// The stereo settings the sliders move, in world units (as the scene's stereo keys).
struct StereoKnobs {
  bool shown = false;  // a stereo mode is on
  double eye_separation = 0.0, convergence = 0.0;
};

// What the user changed on the overlay this frame.
struct OverlayEdits {
  std::optional<WindowLevel> window_level;
  std::optional<StereoKnobs> stereo;
  bool any() const { return window_level || stereo; }
};

class Overlay final : public OverlayPass {
 public:
  Overlay(Window& window, const vk::Instance& instance, vk::Device& device, Presenter& presenter, bool shown);
  ~Overlay() override;
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  void toggle() {
    shown_ = !shown_;
    settle_ = kSettleFrames;
  }
  // ImGui sizes a window from what it drew the frame before: just shown, the overlay needs a frame or
  // two more than the volume does before it stands still.
  bool settling() const { return shown_ && settle_ > 0; }
  // The pointer is over the overlay (or dragging one of its sliders): drags go to it, not the camera.
  bool wants_pointer() const;
  // Lays out this frame's overlay (call once before each present while shown()).
  OverlayEdits build(const OverlayStats& stats, WindowLevel wl, const ValueUnits& units, StereoKnobs stereo);

  void swapchain_made(const vk::Swapchain& swapchain) override;
  void swapchain_going() override;
  bool shown() const override { return shown_; }
  void record(VkCommandBuffer commands, uint32_t index) override;

 private:
  void upload_fonts();

  vk::Device& device_;
  Presenter& presenter_;
  static constexpr int kSettleFrames = 2;
  bool shown_;
  int settle_ = kSettleFrames;
  StereoKnobs stereo_scale_;  // the first stereo settings shown: the sliders' ranges
  vk::Owned<VkDescriptorPool> pool_;
  vk::Owned<VkRenderPass> pass_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;  // pass_'s
  VkExtent2D extent_{};
  std::vector<vk::Owned<VkImageView>> views_;
  std::vector<vk::Owned<VkFramebuffer>> framebuffers_;
};

}  // namespace strata::viewer
