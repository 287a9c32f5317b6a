#include "strata/vk/compute_pipeline.hpp"

#include <vector>

#include "strata/vk/vk_check.hpp"

namespace strata::vk {

Owned<VkDescriptorSetLayout> make_descriptor_set_layout(VkDevice device, std::span<const VkDescriptorType> bindings) {
  std::vector<VkDescriptorSetLayoutBinding> entries;
  for (uint32_t i = 0; i < bindings.size(); ++i)
    entries.push_back({i, bindings[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
  VkDescriptorSetLayoutCreateInfo create{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  create.bindingCount = uint32_t(entries.size());
  create.pBindings = entries.data();
  VkDescriptorSetLayout layout = VK_NULL_HANDLE;
  STRATA_VK(vkCreateDescriptorSetLayout(device, &create, nullptr, &layout));
  return Owned<VkDescriptorSetLayout>(device, layout);
}

Owned<VkPipelineLayout> make_pipeline_layout(VkDevice device, VkDescriptorSetLayout set_layout,
                                             uint32_t push_constant_bytes) {
  VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo create{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  create.setLayoutCount = 1;
  create.pSetLayouts = &set_layout;
  create.pushConstantRangeCount = push_constant_bytes > 0 ? 1 : 0;
  create.pPushConstantRanges = &push;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  STRATA_VK(vkCreatePipelineLayout(device, &create, nullptr, &layout));
  return Owned<VkPipelineLayout>(device, layout);
}

Owned<VkPipeline> make_compute_pipeline(VkDevice device, VkPipelineLayout layout, std::span<const uint32_t> spirv,
                                        const VkSpecializationInfo* specialization) {
  VkShaderModuleCreateInfo module{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  module.codeSize = spirv.size_bytes();
  module.pCode = spirv.data();
  VkShaderModule module_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateShaderModule(device, &module, nullptr, &module_handle));
  Owned<VkShaderModule> shader(device, module_handle);  // only needed while the pipeline is made

  VkComputePipelineCreateInfo create{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  create.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  create.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  create.stage.module = shader.get();
  create.stage.pName = "main";
  create.stage.pSpecializationInfo = specialization;
  create.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  STRATA_VK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &create, nullptr, &pipeline));
  return Owned<VkPipeline>(device, pipeline);
}

DescriptorSet allocate_descriptor_set(VkDevice device, VkDescriptorSetLayout layout,
                                      std::span<const VkDescriptorType> bindings) {
  std::vector<VkDescriptorPoolSize> sizes;
  for (VkDescriptorType type : bindings) sizes.push_back({type, 1});
  VkDescriptorPoolCreateInfo pool{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool.maxSets = 1;
  pool.poolSizeCount = uint32_t(sizes.size());
  pool.pPoolSizes = sizes.data();
  VkDescriptorPool pool_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateDescriptorPool(device, &pool, nullptr, &pool_handle));
  DescriptorSet result{Owned<VkDescriptorPool>(device, pool_handle), VK_NULL_HANDLE};
  VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  allocate.descriptorPool = pool_handle;
  allocate.descriptorSetCount = 1;
  allocate.pSetLayouts = &layout;
  STRATA_VK(vkAllocateDescriptorSets(device, &allocate, &result.set));
  return result;
}

}  // namespace strata::vk
