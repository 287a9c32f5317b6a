#pragma once
// Buffers and images with their own memory (one allocation each: a frame uses a handful), and the
// synchronous upload of host data into an image. The asynchronous transfer path builds on these.
// Their memory is counted in the device's ledger under the use they are made for (device_memory.hpp).
#include <cstddef>
#include <span>

#include <vulkan/vulkan.h>

#include "strata/vk/device.hpp"
#include "strata/vk/device_memory.hpp"
#include "strata/vk/vk_owner.hpp"

namespace strata::vk {

enum class MemoryAccess { device_only, host_mapped };

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Device& device, VkDeviceSize size, VkBufferUsageFlags usage, MemoryAccess access,
         MemoryUse use = MemoryUse::other);
  VkBuffer get() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  // Host pointer for MemoryAccess::host_mapped buffers (memory is host-coherent), else nullptr.
  std::byte* mapped() const { return mapped_; }

 private:
  DeviceMemory memory_;  // declared first: destroyed after the buffer bound to it
  Owned<VkBuffer> buffer_;
  VkDeviceSize size_ = 0;
  std::byte* mapped_ = nullptr;
};

struct ImageCreateInfo {
  VkImageType type = VK_IMAGE_TYPE_2D;
  VkFormat format = VK_FORMAT_R32G32B32A32_SFLOAT;
  VkExtent3D extent{1, 1, 1};
  VkImageUsageFlags usage = 0;
  MemoryUse use = MemoryUse::other;  // volume: a brick slot's texels, what --device-memory budgets
};

class Image {
 public:
  Image() = default;
  Image(const Device& device, const ImageCreateInfo& info);
  VkImage get() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  VkExtent3D extent() const { return info_.extent; }
  VkFormat format() const { return info_.format; }

 private:
  ImageCreateInfo info_;
  DeviceMemory memory_;
  Owned<VkImage> image_;
  Owned<VkImageView> view_;
};

// The bytes an Image made with `info` on `device` allocates, asked of the driver without making one
// (vkGetDeviceImageMemoryRequirements, Vulkan 1.3). Plans against a memory budget count this, not
// texels times texel size: drivers pad (lavapipe rounds a row of a 3D image up to 64 bytes).
VkDeviceSize image_memory_bytes(const Device& device, const ImageCreateInfo& info);

// Copies `texels` (tightly packed, x fastest) into the whole of `image` through a staging buffer and
// leaves it in SHADER_READ_ONLY_OPTIMAL for compute shaders. Waits for the copy to finish.
void upload_image(Device& device, const Image& image, std::span<const std::byte> texels);

// A barrier on a whole colour image, for the call sites that record one (synchronization2).
// With queue families: one half of a queue-family ownership transfer (IGNORED: none).
void image_barrier(VkCommandBuffer commands, VkImage image, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                   VkAccessFlags2 dst_access, uint32_t src_family = VK_QUEUE_FAMILY_IGNORED,
                   uint32_t dst_family = VK_QUEUE_FAMILY_IGNORED);
void memory_barrier(VkCommandBuffer commands, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

}  // namespace strata::vk
