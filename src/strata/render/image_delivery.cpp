#include "strata/render/image_delivery.hpp"

#include <cstring>
#include <stdexcept>
#include <span>
#include <string>
#include <vector>

#include "strata/vk/vk_check.hpp"

namespace strata {

void check_target(const ImageTarget& target, int eyes) {
  auto refuse = [](const std::string& what) { throw std::invalid_argument("render_into: " + what); };
  if (target.device == nullptr) refuse("ImageTarget::device is null");
  if (target.image == VK_NULL_HANDLE) refuse("ImageTarget::image is null");
  if (target.signal == VK_NULL_HANDLE) refuse("ImageTarget::signal is null (a timeline semaphore is required)");
  if (target.final_layout == VK_IMAGE_LAYOUT_UNDEFINED || target.final_layout == VK_IMAGE_LAYOUT_PREINITIALIZED)
    refuse("ImageTarget::final_layout cannot be UNDEFINED or PREINITIALIZED");
  if (target.eye < 0 || target.eye >= eyes)
    refuse("ImageTarget::eye " + std::to_string(target.eye) + " but the view has " + std::to_string(eyes) +
           " eye(s)");
}

ImageDelivery::~ImageDelivery() {
  try {
    device_.wait(last_copy_);
  } catch (const vk::VulkanError&) {
    // A lost device runs nothing more: the buffers can go.
  }
}

void ImageDelivery::deliver(const Image& eye, const ImageTarget& target) {
  if (eye.pixels.empty()) throw std::invalid_argument("render_into: the frame has no image (not rank 0?)");
  // The staging buffer and the command buffer are the previous copy's until it has finished.
  device_.wait(last_copy_);
  const uint32_t width = uint32_t(eye.width), height = uint32_t(eye.height);
  const VkDeviceSize bytes = VkDeviceSize(eye.pixels.size()) * sizeof(glm::vec4);
  if (staging_.size() < bytes)
    staging_ = vk::Buffer(device_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryAccess::host_mapped);
  std::memcpy(staging_.mapped(), eye.pixels.data(), bytes);  // host-coherent: the submit makes it visible
  if (commands_.get() == VK_NULL_HANDLE) commands_ = device_.allocate_command_buffer();
  record(width, height, target);

  std::vector<VkSemaphoreSubmitInfo> waits;
  if (target.wait != VK_NULL_HANDLE) {
    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = target.wait;
    wait.value = target.wait_value;
    wait.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    waits.push_back(wait);
  }
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal.semaphore = target.signal;
  signal.value = target.signal_value;
  signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  last_copy_ = device_.submit(commands_, waits, std::span(&signal, 1));
}

// The barriers are this copy's whole contract with the application (image_delivery.hpp): the first
// waits for everything before it on the queue (and, through the semaphore wait, the application's
// work), the last finishes before the signal.
void ImageDelivery::record(uint32_t width, uint32_t height, const ImageTarget& target) {
  const uint32_t ours = device_.compute_family();
  const bool transfer = target.queue_family != VK_QUEUE_FAMILY_IGNORED && target.queue_family != ours;
  const bool acquire = transfer && target.old_layout != VK_IMAGE_LAYOUT_UNDEFINED;
  VkCommandBuffer cb = commands_.get();
  commands_.begin();
  vk::image_barrier(cb, target.image, target.old_layout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, acquire ? target.queue_family : VK_QUEUE_FAMILY_IGNORED,
                    acquire ? ours : VK_QUEUE_FAMILY_IGNORED);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {width, height, 1};
  vkCmdCopyBufferToImage(cb, staging_.get(), target.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  vk::image_barrier(cb, target.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, target.final_layout,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                    VK_ACCESS_2_NONE, transfer ? ours : VK_QUEUE_FAMILY_IGNORED,
                    transfer ? target.queue_family : VK_QUEUE_FAMILY_IGNORED);
  commands_.end();
}

}  // namespace strata
