#include "vulkan/ray_caster.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "embedded_shaders.hpp"
#include "vulkan/vk_check.hpp"

namespace strata {
namespace {

constexpr uint32_t kWorkgroupSize = 16;  // 16 x 16: the best or tied-best shape on lavapipe

VkFormat texture_format(VoxelType type) {
  switch (type) {
    case VoxelType::uint8: return VK_FORMAT_R8_UNORM;
    case VoxelType::uint16: return VK_FORMAT_R16_UNORM;
    case VoxelType::int16: return VK_FORMAT_R16_UNORM;  // uploaded with the sign bit flipped
    case VoxelType::float32: return VK_FORMAT_R32_SFLOAT;
  }
  throw std::logic_error("unknown voxel type");
}

// int16 maps its full range to [0, 1]; flipping the sign bit turns it into the uint16 that R16_UNORM
// samples to exactly that value, so no float copy is needed.
std::vector<std::byte> int16_as_unorm(const std::vector<std::byte>& data) {
  std::vector<std::byte> out(data.size());
  for (std::size_t i = 0; i < data.size(); i += 2) {
    uint16_t v;
    std::memcpy(&v, &data[i], 2);
    v ^= 0x8000u;
    std::memcpy(&out[i], &v, 2);
  }
  return out;
}

uint32_t group_count(int pixels) { return (uint32_t(pixels) + kWorkgroupSize - 1) / kWorkgroupSize; }

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

RayCaster::RayCaster(vk::Device& device, const Volume& volume, const TransferFunction& transfer_function,
                     RayCastProgram program)
    : device_(device), volume_info_{volume.dims, volume.spacing, volume.type, volume.value_range, {}} {
  uint32_t max_3d = device.limits().maxImageDimension3D;
  if (uint32_t(glm::max(volume.dims.x, glm::max(volume.dims.y, volume.dims.z))) > max_3d)
    throw InputError("volume: dims exceed this device's 3D image limit of " + std::to_string(max_3d));
  volume_image_ = vk::Image(device, {VK_IMAGE_TYPE_3D, texture_format(volume.type),
                                     {uint32_t(volume.dims.x), uint32_t(volume.dims.y), uint32_t(volume.dims.z)},
                                     VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  if (volume.type == VoxelType::int16)
    vk::upload_image(device, volume_image_, int16_as_unorm(volume.data));
  else
    vk::upload_image(device, volume_image_, volume.data);

  std::vector<glm::vec4> table = transfer_function.table(kTransferTableSize);
  transfer_image_ = vk::Image(device, {VK_IMAGE_TYPE_1D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                       {uint32_t(kTransferTableSize), 1, 1},
                                       VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  vk::upload_image(device, transfer_image_, std::as_bytes(std::span(table)));

  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = sampler.minFilter = VK_FILTER_LINEAR;
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkSampler sampler_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateSampler(device.get(), &sampler, nullptr, &sampler_handle));
  sampler_ = vk::Owned<VkSampler>(device.get(), sampler_handle);

  params_ = vk::Buffer(device, sizeof(shared::RayCastParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                       vk::MemoryAccess::host_mapped);
  create_pipeline(program);
  commands_ = device.allocate_command_buffer();
  warm_up();
}

// Lavapipe compiles a pipeline's shader at its first dispatch (seconds for this one): pay that here,
// in start-up, so frame timings measure rendering alone.
void RayCaster::warm_up() {
  Camera camera;
  camera.eye = glm::dvec3(0.0, -2.0 * glm::length(volume_info_.extent()), 0.0);
  RenderSettings settings;
  settings.step = glm::length(volume_info_.extent()) / 4.0;
  render(camera_rays(camera, 1, 1), 1, 1, settings);
}

void RayCaster::create_pipeline(RayCastProgram program) {
  VkDevice device = device_.get();
  VkDescriptorSetLayoutBinding bindings[] = {
      {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {2, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
      {4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
  };
  VkDescriptorSetLayoutCreateInfo layout{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  layout.bindingCount = 5;
  layout.pBindings = bindings;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  STRATA_VK(vkCreateDescriptorSetLayout(device, &layout, nullptr, &set_layout));
  set_layout_ = vk::Owned<VkDescriptorSetLayout>(device, set_layout);

  VkPipelineLayoutCreateInfo pipeline_layout{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pipeline_layout.setLayoutCount = 1;
  pipeline_layout.pSetLayouts = &set_layout;
  VkPipelineLayout pipeline_layout_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreatePipelineLayout(device, &pipeline_layout, nullptr, &pipeline_layout_handle));
  pipeline_layout_ = vk::Owned<VkPipelineLayout>(device, pipeline_layout_handle);

  std::span<const uint32_t> code =
      program == RayCastProgram::emission_absorption ? shaders::ray_cast() : shaders::sampling_loop();
  VkShaderModuleCreateInfo module{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  module.codeSize = code.size_bytes();
  module.pCode = code.data();
  VkShaderModule module_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateShaderModule(device, &module, nullptr, &module_handle));
  vk::Owned<VkShaderModule> shader(device, module_handle);

  VkComputePipelineCreateInfo pipeline{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pipeline.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  pipeline.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipeline.stage.module = shader.get();
  pipeline.stage.pName = "main";
  pipeline.layout = pipeline_layout_handle;
  VkPipeline pipeline_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &pipeline, nullptr, &pipeline_handle));
  pipeline_ = vk::Owned<VkPipeline>(device, pipeline_handle);

  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2},
                                  {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1}};
  VkDescriptorPoolCreateInfo pool{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool.maxSets = 1;
  pool.poolSizeCount = 4;
  pool.pPoolSizes = sizes;
  VkDescriptorPool pool_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateDescriptorPool(device, &pool, nullptr, &pool_handle));
  descriptor_pool_ = vk::Owned<VkDescriptorPool>(device, pool_handle);
  VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  allocate.descriptorPool = pool_handle;
  allocate.descriptorSetCount = 1;
  allocate.pSetLayouts = &set_layout;
  STRATA_VK(vkAllocateDescriptorSets(device, &allocate, &descriptor_set_));

  VkDescriptorImageInfo volume{sampler_.get(), volume_image_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkDescriptorImageInfo transfer{sampler_.get(), transfer_image_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkDescriptorBufferInfo params{params_.get(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet writes[3] = {};
  for (uint32_t i = 0; i < 3; ++i) {
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = descriptor_set_;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
  }
  writes[0].descriptorType = writes[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  writes[0].pImageInfo = &volume;
  writes[1].pImageInfo = &transfer;
  writes[2].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  writes[2].pBufferInfo = &params;
  vkUpdateDescriptorSets(device, 3, writes, 0, nullptr);
}

void RayCaster::ensure_frame_resources(int width, int height) {
  if (width == frame_width_ && height == frame_height_) return;
  output_image_ = vk::Image(device_, {VK_IMAGE_TYPE_2D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                      {uint32_t(width), uint32_t(height), 1},
                                      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
  readback_ = vk::Buffer(device_, VkDeviceSize(width) * VkDeviceSize(height) * sizeof(glm::vec4),
                         VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryAccess::host_mapped);
  sample_counts_ = vk::Buffer(device_, VkDeviceSize(group_count(width)) * group_count(height) * sizeof(uint32_t),
                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryAccess::host_mapped);
  VkDescriptorImageInfo output{VK_NULL_HANDLE, output_image_.view(), VK_IMAGE_LAYOUT_GENERAL};
  VkDescriptorBufferInfo counts{sample_counts_.get(), 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet writes[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
  writes[0].dstSet = writes[1].dstSet = descriptor_set_;
  writes[0].dstBinding = 3;
  writes[0].descriptorCount = 1;
  writes[0].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  writes[0].pImageInfo = &output;
  writes[1].dstBinding = 4;
  writes[1].descriptorCount = 1;
  writes[1].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  writes[1].pBufferInfo = &counts;
  vkUpdateDescriptorSets(device_.get(), 2, writes, 0, nullptr);
  frame_width_ = width;
  frame_height_ = height;
}

void RayCaster::record(int width, int height) {
  VkCommandBuffer cb = commands_.get();
  commands_.begin();
  // The previous frame's contents are discarded: UNDEFINED -> GENERAL, after the last copy read it.
  vk::image_barrier(cb, output_image_.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.get());
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &descriptor_set_, 0,
                          nullptr);
  vkCmdDispatch(cb, group_count(width), group_count(height), 1);
  vk::image_barrier(cb, output_image_.get(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {uint32_t(width), uint32_t(height), 1};
  vkCmdCopyImageToBuffer(cb, output_image_.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.get(), 1, &region);
  // Both the copied pixels and the shader's sample counts are read by the host after the wait.
  vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  commands_.end();
}

Image RayCaster::render(const CameraRays& rays, int width, int height, const RenderSettings& settings,
                        FrameTimings* timings) {
  shared::RayCastParams params = make_ray_cast_params(volume_info_, rays, width, height, settings);
  ensure_frame_resources(width, height);
  std::memcpy(params_.mapped(), &params, sizeof(params));
  record(width, height);

  auto start = std::chrono::steady_clock::now();
  device_.wait(device_.submit(commands_));
  double render_ms = elapsed_ms(start);

  start = std::chrono::steady_clock::now();
  Image image(width, height);
  std::memcpy(image.pixels.data(), readback_.mapped(), image.pixels.size() * sizeof(glm::vec4));
  const auto* counts = reinterpret_cast<const uint32_t*>(sample_counts_.mapped());
  uint64_t samples = std::accumulate(counts, counts + group_count(width) * group_count(height), uint64_t(0));
  if (timings != nullptr) *timings = {render_ms, elapsed_ms(start), samples};
  return image;
}

}  // namespace strata
