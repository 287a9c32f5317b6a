#pragma once
// The few calls every compute pass makes: a descriptor set layout of plain bindings, a pipeline
// layout, a compute pipeline from embedded SPIR-V, and one descriptor set from its own pool.
#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "strata/vk/vk_owner.hpp"

namespace strata::vk {

// Binding i has type bindings[i], one descriptor, visible to the compute stage.
Owned<VkDescriptorSetLayout> make_descriptor_set_layout(VkDevice device, std::span<const VkDescriptorType> bindings);
Owned<VkPipelineLayout> make_pipeline_layout(VkDevice device, VkDescriptorSetLayout set_layout,
                                             uint32_t push_constant_bytes = 0);
Owned<VkPipeline> make_compute_pipeline(VkDevice device, VkPipelineLayout layout, std::span<const uint32_t> spirv,
                                        const VkSpecializationInfo* specialization = nullptr);

// A pool sized for exactly one set with these bindings, and the set allocated from it (freed with
// the pool).
struct DescriptorSet {
  Owned<VkDescriptorPool> pool;
  VkDescriptorSet set = VK_NULL_HANDLE;
};
DescriptorSet allocate_descriptor_set(VkDevice device, VkDescriptorSetLayout layout,
                                      std::span<const VkDescriptorType> bindings);

}  // namespace strata::vk
