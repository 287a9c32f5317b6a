#include "strata/render/gpu_compositor.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "strata/shaders/embedded_shaders.hpp"
#include "strata/vk/compute_pipeline.hpp"
#include "strata/vk/vk_check.hpp"

namespace strata {
namespace {

constexpr uint32_t kWorkgroupWidth = 64;  // composite.comp's local_size_x
// Never allocate less: a zero-sized buffer is invalid, and tiny frames should not reallocate.
constexpr VkDeviceSize kMinimumBufferBytes = 64 * 1024;

struct PushConstants {
  int32_t width, height, count;
};

struct PartialEntry {  // two ivec4 in composite.comp
  glm::ivec4 rect;
  glm::ivec4 offset;
};

VkWriteDescriptorSet storage_write(VkDescriptorSet set, uint32_t binding, const VkDescriptorBufferInfo* info) {
  VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  write.dstSet = set;
  write.dstBinding = binding;
  write.descriptorCount = 1;
  write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  write.pBufferInfo = info;
  return write;
}

// Grows `buffer` to hold `bytes`; true if it was replaced (its descriptor must then be rewritten).
bool grow(const vk::Device& device, vk::Buffer& buffer, VkDeviceSize bytes) {
  if (buffer.get() != VK_NULL_HANDLE && buffer.size() >= bytes) return false;
  buffer = vk::Buffer(device, std::max(bytes, kMinimumBufferBytes), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                      vk::MemoryAccess::host_mapped);
  return true;
}

std::vector<const PartialImage*> non_empty(std::span<const PartialImage* const> front_to_back) {
  std::vector<const PartialImage*> partials;
  for (const PartialImage* p : front_to_back) {
    if (p == nullptr || p->rect.empty()) continue;
    if (p->pixels.size() < p->rect.area())
      throw std::invalid_argument("GpuCompositor: partial of brick " + std::to_string(p->brick) + " has " +
                                  std::to_string(p->pixels.size()) + " pixels for a rect of " +
                                  std::to_string(p->rect.area()));
    partials.push_back(p);
  }
  return partials;
}

}  // namespace

GpuCompositor::GpuCompositor(vk::Device& device) : device_(device) {
  create_pipeline();
  create_descriptor_set();
  commands_ = device.allocate_command_buffer();
  // Lavapipe compiles the shader at its first dispatch: pay that here, not in the first frame.
  composite({}, 1, 1);
}

// Bindings: every partial's pixels, the partials' rects and offsets, the output image.
constexpr VkDescriptorType kBindings[] = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                          VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};

void GpuCompositor::create_pipeline() {
  VkDevice device = device_.get();
  set_layout_ = vk::make_descriptor_set_layout(device, kBindings);
  pipeline_layout_ = vk::make_pipeline_layout(device, set_layout_.get(), sizeof(PushConstants));
  pipeline_ = vk::make_compute_pipeline(device, pipeline_layout_.get(), shaders::composite());
}

void GpuCompositor::create_descriptor_set() {
  vk::DescriptorSet descriptors = vk::allocate_descriptor_set(device_.get(), set_layout_.get(), kBindings);
  pool_ = std::move(descriptors.pool);
  set_ = descriptors.set;
}

void GpuCompositor::check_limits(const Sizes& sizes, int width, int height) const {
  const uint32_t* groups = device_.limits().maxComputeWorkGroupCount;
  if ((uint32_t(width) + kWorkgroupWidth - 1) / kWorkgroupWidth > groups[0] || uint32_t(height) > groups[1])
    throw std::runtime_error("GpuCompositor: a " + std::to_string(width) + "x" + std::to_string(height) +
                             " image exceeds " + device_.name() +
                             "'s workgroup count limit; composite on the CPU (composite_front_to_back)");
  VkDeviceSize limit = device_.limits().maxStorageBufferRange;
  VkDeviceSize largest = std::max({sizes.pixels, sizes.partials, sizes.output});
  if (largest <= limit) return;
  throw std::runtime_error("GpuCompositor: " + std::to_string(sizes.pixels) + " bytes of partial pixels and a " +
                           std::to_string(sizes.output) + "-byte image exceed " + device_.name() +
                           "'s storage buffer limit of " + std::to_string(limit) +
                           " bytes (maxStorageBufferRange); composite on the CPU (composite_front_to_back)");
}

// The set is never in use here: every composite waits for its dispatch before returning.
void GpuCompositor::ensure_capacity(const Sizes& sizes) {
  bool replaced = grow(device_, pixels_, sizes.pixels);
  replaced |= grow(device_, partials_, sizes.partials);
  replaced |= grow(device_, output_, sizes.output);
  if (!replaced) return;
  VkDescriptorBufferInfo infos[] = {{pixels_.get(), 0, VK_WHOLE_SIZE},
                                    {partials_.get(), 0, VK_WHOLE_SIZE},
                                    {output_.get(), 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet writes[] = {storage_write(set_, 0, &infos[0]), storage_write(set_, 1, &infos[1]),
                                   storage_write(set_, 2, &infos[2])};
  vkUpdateDescriptorSets(device_.get(), 3, writes, 0, nullptr);
}

void GpuCompositor::upload(std::span<const PartialImage* const> partials) {
  auto* entries = reinterpret_cast<PartialEntry*>(partials_.mapped());
  std::byte* pixels = pixels_.mapped();
  std::size_t offset = 0;  // in pixels
  for (const PartialImage* p : partials) {
    const Rect& r = p->rect;
    *entries++ = {glm::ivec4(r.x, r.y, r.width, r.height), glm::ivec4(int(offset), 0, 0, 0)};
    std::memcpy(pixels + offset * sizeof(glm::vec4), p->pixels.data(), r.area() * sizeof(glm::vec4));
    offset += r.area();
  }
}

void GpuCompositor::record(int width, int height, int count) {
  VkCommandBuffer cb = commands_.get();
  commands_.begin();
  // The submission already makes earlier host writes visible; the barrier states the dependency.
  vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &set_, 0, nullptr);
  PushConstants push{width, height, count};
  vkCmdPushConstants(cb, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
  vkCmdDispatch(cb, (uint32_t(width) + kWorkgroupWidth - 1) / kWorkgroupWidth, uint32_t(height), 1);
  vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  commands_.end();
}

Image GpuCompositor::composite(std::span<const PartialImage* const> front_to_back, int width, int height) {
  if (width < 0 || height < 0) throw std::invalid_argument("GpuCompositor: negative image size");
  std::vector<const PartialImage*> partials = non_empty(front_to_back);
  Image out(width, height);
  if (out.pixels.empty()) return out;
  Sizes sizes;
  for (const PartialImage* p : partials) sizes.pixels += p->rect.area() * sizeof(glm::vec4);
  sizes.partials = partials.size() * sizeof(PartialEntry);
  sizes.output = out.pixels.size() * sizeof(glm::vec4);
  check_limits(sizes, width, height);
  ensure_capacity(sizes);
  upload(partials);
  record(width, height, int(partials.size()));
  device_.wait(device_.submit(commands_));
  std::memcpy(out.pixels.data(), output_.mapped(), sizes.output);
  return out;
}

}  // namespace strata
