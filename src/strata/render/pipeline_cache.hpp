#pragma once
// The ray caster's compute pipelines on one device: one descriptor set layout and pipeline layout, and
// a pipeline per variant (the specialization constants a render needs), each compiled at its first
// use so that a scene pays only for the variants it renders with. Used from one host thread at a time.
#include <iterator>

#include <vulkan/vulkan.h>

#include "strata/core/scene.hpp"
#include "strata/shaders/ray_cast_params.h"
#include "strata/vk/device.hpp"
#include "strata/vk/vk_owner.hpp"

namespace strata {

// Which compute program runs: the renderer, or the bare sampling loop it is benchmarked against.
enum class RayCastProgram { emission_absorption, sampling_loop };

// The descriptor types by binding number (ray_cast_params.h). The parameters and the sample counts
// are dynamic: every brick of a frame has its own range of one buffer, chosen when its dispatch is
// recorded, so a device's bricks go in one submission.
inline constexpr VkDescriptorType kRayCastBindings[] = {
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_VOLUME
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_TRANSFER_FUNCTION
    VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC,  // STRATA_BINDING_PARAMS
    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,           // STRATA_BINDING_RADIANCE
    VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC,  // STRATA_BINDING_SAMPLE_COUNTS
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_OCCUPANCY
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_PREINTEGRATED
    VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,  // STRATA_BINDING_SAMPLE_LEVELS
};
static_assert(std::size(kRayCastBindings) == STRATA_BINDING_COUNT);

class PipelineCache {
 public:
  static constexpr unsigned kVariants = 1u << STRATA_CONSTANT_COUNT;

  PipelineCache(const vk::Device& device, RayCastProgram program);

  // Bit i is specialization constant i (ray_cast_params.h): bricked, skipping, shading,
  // pre-integration, cubic filter, adaptive sampling (max_level > 0), clipping.
  static unsigned variant(bool bricked, const RenderSettings& settings);
  VkPipeline pipeline(unsigned variant);
  VkDescriptorSetLayout set_layout() const { return set_layout_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }

 private:
  VkDevice device_;
  RayCastProgram program_;
  vk::Owned<VkDescriptorSetLayout> set_layout_;
  vk::Owned<VkPipelineLayout> layout_;
  vk::Owned<VkPipeline> pipelines_[kVariants];
};

}  // namespace strata
