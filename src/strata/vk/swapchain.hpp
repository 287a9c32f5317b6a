#pragma once
// Presentation: the owner of a window's VkSurfaceKHR, and a swapchain of images the host copies
// finished frames into. Nothing here knows the window system: the viewer makes the surface (GLFW) and
// hands it over. Frames are written with transfers, so the swapchain asks for TRANSFER_DST usage, and
// TRANSFER_SRC too so that a presented image can be read back for screenshots; COLOR_ATTACHMENT as well
// where the surface offers it, so that an application can draw over the copy (the viewer's overlay).
#include <cstdint>
#include <optional>
#include <vector>

#include <vulkan/vulkan.h>

#include "strata/vk/device.hpp"
#include "strata/vk/instance.hpp"
#include "strata/vk/vk_owner.hpp"

namespace strata::vk {

// Swapchains are device children like the rest: Owned<VkSwapchainKHR> destroys them here.
template <>
struct DestroyTraits<VkSwapchainKHR> {
  static void destroy(VkDevice device, VkSwapchainKHR h) { vkDestroySwapchainKHR(device, h, nullptr); }
};

// A surface belongs to the instance, not a device, so it has an owner of its own.
class Surface {
 public:
  Surface() = default;
  Surface(VkInstance instance, VkSurfaceKHR surface) : instance_(instance), surface_(surface) {}
  Surface(Surface&& other) noexcept;
  Surface& operator=(Surface&& other) noexcept;
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;
  ~Surface();
  VkSurfaceKHR get() const { return surface_; }

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
};

enum class PixelOrder { bgra, rgba };

struct SwapchainFormat {
  VkFormat format = VK_FORMAT_UNDEFINED;
  PixelOrder order = PixelOrder::bgra;
  // Whether the format is *_SRGB. Either way the host writes sRGB-encoded bytes: a transfer copies
  // bytes without conversion, and a UNORM swapchain image is shown as if its bytes were sRGB.
  bool srgb = false;
};

class Swapchain {
 public:
  // `wanted` is used when the surface leaves the size to the application (Wayland); `old` (may be
  // null) is retired by the new one. Throws if the device's queue cannot present to the surface.
  Swapchain(const Device& device, VkSurfaceKHR surface, VkExtent2D wanted, VkSwapchainKHR old = VK_NULL_HANDLE);

  VkSwapchainKHR get() const { return swapchain_.get(); }
  VkExtent2D extent() const { return extent_; }
  const SwapchainFormat& format() const { return format_; }
  VkPresentModeKHR present_mode() const { return present_mode_; }
  const std::vector<VkImage>& images() const { return images_; }
  // The images may be colour attachments (the surface allows it; lavapipe's does).
  bool color_attachment() const { return color_attachment_; }

  // The next image's index once `acquired` is signalled, or nothing when the swapchain is out of date
  // (the window was resized: make a new one). Suboptimal counts as acquired.
  std::optional<uint32_t> acquire(VkSemaphore acquired) const;
  // Queues image `index` for presentation after `ready`; false when out of date or suboptimal.
  bool present(uint32_t index, VkSemaphore ready) const;

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkExtent2D extent_{};
  SwapchainFormat format_;
  VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
  bool color_attachment_ = false;
  Owned<VkSwapchainKHR> swapchain_;
  std::vector<VkImage> images_;  // owned by the swapchain
};

}  // namespace strata::vk
