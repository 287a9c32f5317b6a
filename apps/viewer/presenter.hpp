#pragma once
// Puts host-made frames on the screen: each frame's bytes go into a host-visible staging buffer and
// are copied into the acquired swapchain image, which is then presented. Two frames in flight, each
// with its own staging buffer, command buffer and acquire semaphore; the host waits on the device's
// timeline for a slot's previous use (never for the whole queue). An OverlayPass may draw over the
// copied frame in the swapchain image. Optionally the presented image (overlay and all) is copied back
// out of the swapchain image, for screenshots.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <strata/vk/device.hpp>
#include <strata/vk/gpu_resources.hpp>
#include <strata/vk/swapchain.hpp>

namespace strata::viewer {

struct Screenshot {
  int width = 0, height = 0;
  vk::PixelOrder order = vk::PixelOrder::bgra;
  std::vector<std::byte> pixels;  // width * height * 4
};

// What a frame must do about the window's size before it draws: a swapchain of another size is made
// anew (X11 drivers, lavapipe's among them, need not report a resize as out of date), and a
// minimized window (0 x 0) has nothing to draw into.
enum class SizeChange { none, resized, minimized };
SizeChange size_change(VkExtent2D framebuffer, VkExtent2D swapchain);

// Something drawn over the frame in the swapchain image before it is presented (overlay.hpp). The
// presenter's barriers order its drawing after the copy and before the read-back and the present.
class OverlayPass {
 public:
  virtual ~OverlayPass() = default;
  // The swapchain was made, or made anew: framebuffers over its images. The queue is idle.
  virtual void swapchain_made(const vk::Swapchain& swapchain) = 0;
  // The swapchain is about to go (the queue is idle): what was made over its images goes first.
  virtual void swapchain_going() = 0;
  // Whether to draw over this frame; record() is called only then.
  virtual bool shown() const = 0;
  // Records the drawing into image `index`, which is in COLOR_ATTACHMENT_OPTIMAL before and after.
  virtual void record(VkCommandBuffer commands, uint32_t index) = 0;
};

class Presenter {
 public:
  Presenter(vk::Device& device, VkSurfaceKHR surface, VkExtent2D wanted);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  VkExtent2D extent() const { return swapchain_->extent(); }
  const vk::SwapchainFormat& format() const { return swapchain_->format(); }
  VkPresentModeKHR present_mode() const { return swapchain_->present_mode(); }

  // `fill` writes extent().width * extent().height * 4 bytes. Returns false when the window changed
  // size: the swapchain was made anew for `wanted` and the frame should be made again at the new size.
  using Fill = std::function<void(std::byte* pixels)>;
  bool present(const Fill& fill, bool read_back, VkExtent2D wanted);
  // The image of the last present() with read_back, as it is in the swapchain image.
  const Screenshot& screenshot() const;
  // A new swapchain, staging and read-back buffers for a window now `wanted` (not 0 x 0) in size.
  // Waits for the queue: only on a resize.
  void resize(VkExtent2D wanted);
  // Draw `overlay` over every frame it is shown() on, from the next present on; null: no overlay (the
  // queue is waited for, so the old one's objects may go). Borrowed until replaced.
  void set_overlay(OverlayPass* overlay);
  const vk::Swapchain& swapchain() const { return *swapchain_; }

 private:
  struct Slot;
  void make_slots();
  void record(Slot& slot, uint32_t index, bool read_back) const;
  void wait_until_presents_are_done() const;
  void keep_screenshot(const Slot& slot);

  vk::Device& device_;
  VkSurfaceKHR surface_;
  std::unique_ptr<vk::Swapchain> swapchain_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<vk::Owned<VkSemaphore>> ready_;  // per swapchain image: the copy is done, present it
  std::size_t frame_ = 0;
  std::optional<Screenshot> screenshot_;
  OverlayPass* overlay_ = nullptr;
};

}  // namespace strata::viewer
