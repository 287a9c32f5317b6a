#pragma once
// A finished frame's eye copied into an application's VkImage (Renderer::render_into), on one device,
// with the synchronization the application states: an optional semaphore value Strata's copy waits
// for, and a timeline value Strata signals once the image is written.
//
// Owns: a host-visible staging buffer and a command buffer on the device, reused for every frame; a
// frame waits on the host for the previous frame's copy before it writes them again (usually long
// done). Borrows the vk::Device, which must outlive it; the destructor waits for the last copy.
// Threads: one at a time. Throws std::invalid_argument for a target it cannot use, vk::VulkanError.
#include <cstdint>

#include <vulkan/vulkan.h>

#include "strata/core/image.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"

namespace strata {

// The application's image and what Strata synchronizes with.
//
// The image: on `device`'s VkDevice, 2D, VK_FORMAT_R32G32B32A32_SFLOAT, one mip level and one layer,
// at least view.width x view.height texels, created with VK_IMAGE_USAGE_TRANSFER_DST_BIT (Vulkan cannot
// be asked a VkImage's format, extent or usage, so this is not checked; the validation layer reports
// a mismatch). Texels (0, 0) to (width - 1, height - 1) receive the eye's linear premultiplied RGBA,
// bit for bit what Renderer::render gives in Frame::eyes[eye], row 0 first; the rest is untouched.
//
// Synchronization, precisely:
//  - Before: Strata waits for nothing of the application's except `wait` (a timeline or binary
//    semaphore; value ignored for binary), waited for at every pipeline stage before the image's
//    layout changes. Without it, the application must have finished every use of the image (on the
//    device) before calling render_into, e.g. by waiting on the host.
//  - The copy runs on the device's compute queue (locking its queue mutex, the application's if it
//    gave one when the device was adopted). The image goes from `old_layout` (UNDEFINED: its contents
//    are discarded) to TRANSFER_DST_OPTIMAL, is written, and goes to `final_layout`.
//  - After: `signal` (a timeline semaphore on the device) is signalled with `signal_value` when the
//    copy and the final layout transition are complete and their writes are available; the
//    application waits for that value (vkWaitSemaphores, or as a submission's wait semaphore at the
//    stage that reads the image) before using the image. signal_value must be greater than every
//    value signalled or to be signalled before it, as Vulkan requires of a timeline.
//  - Queue families: `queue_family` is the family the application uses the image on, for an image
//    with VK_SHARING_MODE_EXCLUSIVE. When it differs from the device's compute family, Strata records
//    the acquire half of an ownership transfer from it (unless old_layout is UNDEFINED) and the release
//    half back to it, with the same layouts; the application records the matching release before
//    `wait` is signalled and the matching acquire after waiting for `signal_value`. IGNORED (or
//    CONCURRENT sharing): no transfer.
//  - render_into returns once the copy is submitted; it does not wait on the host for it.
struct ImageTarget {
  vk::Device* device = nullptr;  // the image's device (usually one of RendererOptions::adopted_devices)
  VkImage image = VK_NULL_HANDLE;
  VkImageLayout old_layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout final_layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  int eye = 0;  // 0: mono or left; 1: right
  VkSemaphore signal = VK_NULL_HANDLE;  // timeline, required
  uint64_t signal_value = 0;
  VkSemaphore wait = VK_NULL_HANDLE;  // optional
  uint64_t wait_value = 0;
  uint32_t queue_family = VK_QUEUE_FAMILY_IGNORED;
};

class ImageDelivery {
 public:
  explicit ImageDelivery(vk::Device& device) : device_(device) {}
  ~ImageDelivery();
  ImageDelivery(const ImageDelivery&) = delete;
  ImageDelivery& operator=(const ImageDelivery&) = delete;

  vk::Device& device() const { return device_; }
  // Copies `eye` into target.image as ImageTarget says.
  void deliver(const Image& eye, const ImageTarget& target);

 private:
  void record(uint32_t width, uint32_t height, const ImageTarget& target);

  vk::Device& device_;
  vk::Buffer staging_;
  vk::CommandBuffer commands_;
  vk::SyncPoint last_copy_;
};

// Throws std::invalid_argument naming the first field of `target` that cannot be right.
void check_target(const ImageTarget& target, int eyes);

}  // namespace strata
