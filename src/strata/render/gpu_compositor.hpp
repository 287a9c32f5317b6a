#pragma once
// Front-to-back "over" of partial images as a compute shader (shaders/composite.comp): the GPU twin of
// composite_front_to_back, with the same formula (shaders/compositing.h) in the same order, so both
// give the same image. On lavapipe the CPU path is faster (shared/perf-notes.md); this one is for
// devices with their own memory bandwidth, and measured by `strata bench composite`.
//
// Buffers live in host-mapped memory, are grown to the largest frame seen and reused (a fresh
// allocation's first write pays page faults). Used from one host thread at a time, like its Device.
#include <span>

#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"
#include "strata/vk/vk_owner.hpp"

namespace strata {

class GpuCompositor {
 public:
  explicit GpuCompositor(vk::Device& device);
  GpuCompositor(const GpuCompositor&) = delete;
  GpuCompositor& operator=(const GpuCompositor&) = delete;

  // `front_to_back` lists the partials nearest first; empty ones (and nullptr) are skipped. Throws
  // std::runtime_error if the pixels or the image exceed the device's maxStorageBufferRange or its
  // workgroup counts (the CPU path, composite_front_to_back, has no such limit), and
  // std::invalid_argument on a partial with fewer pixels than its rect. Waits for the device.
  Image composite(std::span<const PartialImage* const> front_to_back, int width, int height);
  vk::Device& device() const { return device_; }

 private:
  struct Sizes {
    VkDeviceSize pixels = 0, partials = 0, output = 0;
  };
  void create_pipeline();
  void create_descriptor_set();
  void check_limits(const Sizes& sizes, int width, int height) const;
  void ensure_capacity(const Sizes& sizes);
  void upload(std::span<const PartialImage* const> partials);
  void record(int width, int height, int count);

  vk::Device& device_;
  vk::Owned<VkDescriptorSetLayout> set_layout_;
  vk::Owned<VkPipelineLayout> pipeline_layout_;
  vk::Owned<VkPipeline> pipeline_;
  vk::Owned<VkDescriptorPool> pool_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  vk::Buffer pixels_;    // binding 0: every partial's pixels, concatenated
  vk::Buffer partials_;  // binding 1: per partial, its rect and the offset of its first pixel
  vk::Buffer output_;    // binding 2: the composited image
  vk::CommandBuffer commands_;
};

}  // namespace strata
