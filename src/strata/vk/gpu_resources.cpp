#include "strata/vk/gpu_resources.hpp"

#include <cstring>
#include <stdexcept>

#include "strata/vk/vk_check.hpp"

namespace strata::vk {
namespace {

VkImageViewType view_type(VkImageType type) {
  switch (type) {
    case VK_IMAGE_TYPE_1D: return VK_IMAGE_VIEW_TYPE_1D;
    case VK_IMAGE_TYPE_3D: return VK_IMAGE_VIEW_TYPE_3D;
    default: return VK_IMAGE_VIEW_TYPE_2D;
  }
}

VkImageCreateInfo image_create_info(const ImageCreateInfo& info) {
  VkImageCreateInfo create{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  create.imageType = info.type;
  create.format = info.format;
  create.extent = info.extent;
  create.mipLevels = 1;
  create.arrayLayers = 1;
  create.samples = VK_SAMPLE_COUNT_1_BIT;
  create.tiling = VK_IMAGE_TILING_OPTIMAL;
  create.usage = info.usage;
  create.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  create.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  return create;
}

}  // namespace

VkDeviceSize image_memory_bytes(const Device& device, const ImageCreateInfo& info) {
  const VkImageCreateInfo create = image_create_info(info);
  VkDeviceImageMemoryRequirements query{VK_STRUCTURE_TYPE_DEVICE_IMAGE_MEMORY_REQUIREMENTS};
  query.pCreateInfo = &create;
  VkMemoryRequirements2 needs{VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2};
  vkGetDeviceImageMemoryRequirements(device.get(), &query, &needs);
  return needs.memoryRequirements.size;
}

Buffer::Buffer(const Device& device, VkDeviceSize size, VkBufferUsageFlags usage, MemoryAccess access,
               MemoryUse use)
    : size_(size) {
  VkBufferCreateInfo create{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  create.size = size;
  create.usage = usage;
  create.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  STRATA_VK(vkCreateBuffer(device.get(), &create, nullptr, &buffer));
  buffer_ = Owned<VkBuffer>(device.get(), buffer);
  VkMemoryRequirements needs;
  vkGetBufferMemoryRequirements(device.get(), buffer, &needs);
  bool host = access == MemoryAccess::host_mapped;
  memory_ = DeviceMemory(device, needs,
                         host ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                              : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                         use);
  STRATA_VK(vkBindBufferMemory(device.get(), buffer, memory_.get(), 0));
  if (host) {
    void* pointer = nullptr;
    STRATA_VK(vkMapMemory(device.get(), memory_.get(), 0, VK_WHOLE_SIZE, 0, &pointer));
    mapped_ = static_cast<std::byte*>(pointer);
  }
}

Image::Image(const Device& device, const ImageCreateInfo& info) : info_(info) {
  const VkImageCreateInfo create = image_create_info(info);
  VkImage image = VK_NULL_HANDLE;
  STRATA_VK(vkCreateImage(device.get(), &create, nullptr, &image));
  image_ = Owned<VkImage>(device.get(), image);
  VkMemoryRequirements needs;
  vkGetImageMemoryRequirements(device.get(), image, &needs);
  memory_ = DeviceMemory(device, needs, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, info.use);
  STRATA_VK(vkBindImageMemory(device.get(), image, memory_.get(), 0));

  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = image;
  view.viewType = view_type(info.type);
  view.format = info.format;
  view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateImageView(device.get(), &view, nullptr, &view_handle));
  view_ = Owned<VkImageView>(device.get(), view_handle);
}

void image_barrier(VkCommandBuffer commands, VkImage image, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                   VkAccessFlags2 dst_access, uint32_t src_family, uint32_t dst_family) {
  VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  barrier.srcStageMask = src_stage;
  barrier.srcAccessMask = src_access;
  barrier.dstStageMask = dst_stage;
  barrier.dstAccessMask = dst_access;
  barrier.oldLayout = from;
  barrier.newLayout = to;
  barrier.srcQueueFamilyIndex = src_family;
  barrier.dstQueueFamilyIndex = dst_family;
  barrier.image = image;
  barrier.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dependency.imageMemoryBarrierCount = 1;
  dependency.pImageMemoryBarriers = &barrier;
  vkCmdPipelineBarrier2(commands, &dependency);
}

void memory_barrier(VkCommandBuffer commands, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  VkMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  barrier.srcStageMask = src_stage;
  barrier.srcAccessMask = src_access;
  barrier.dstStageMask = dst_stage;
  barrier.dstAccessMask = dst_access;
  VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dependency.memoryBarrierCount = 1;
  dependency.pMemoryBarriers = &barrier;
  vkCmdPipelineBarrier2(commands, &dependency);
}

void upload_image(Device& device, const Image& image, std::span<const std::byte> texels) {
  Buffer staging(device, texels.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryAccess::host_mapped);
  std::memcpy(staging.mapped(), texels.data(), texels.size());
  CommandBuffer commands = device.allocate_command_buffer();
  commands.begin();
  image_barrier(commands.get(), image.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = image.extent();
  vkCmdCopyBufferToImage(commands.get(), staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                         &region);
  image_barrier(commands.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  commands.end();
  device.wait(device.submit(commands));
}

}  // namespace strata::vk
