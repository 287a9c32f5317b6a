#include "strata/render/transfer_tables.hpp"

#include "strata/core/preintegration.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/vk/vk_check.hpp"

namespace strata {

TransferTables::TransferTables(vk::Device& device, const TransferFunction& transfer_function)
    : device_(device), transfer_function_(transfer_function) {
  set(transfer_function);

  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = sampler.minFilter = VK_FILTER_LINEAR;
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkSampler handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateSampler(device.get(), &sampler, nullptr, &handle));
  sampler_ = vk::Owned<VkSampler>(device.get(), handle);
}

void TransferTables::set(const TransferFunction& transfer_function) {
  const int texels = transfer_table_size(transfer_function);
  if (uint32_t(texels) > device_.limits().maxImageDimension1D)
    throw VulkanError(VK_ERROR_FEATURE_NOT_PRESENT, "TransferTables: the transfer function's table needs " +
                      std::to_string(texels) + " texels, more than device " + device_.name() +
                      "'s 1D images hold (" + std::to_string(device_.limits().maxImageDimension1D) + ")");
  transfer_function_ = transfer_function;
  point_texels_ = texels;
  const std::vector<glm::vec4> table = transfer_function.table(point_texels_);
  point_table_ = vk::Image(device_, {VK_IMAGE_TYPE_1D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                     {uint32_t(point_texels_), 1, 1},
                                     VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  vk::upload_image(device_, point_table_, std::as_bytes(std::span(table)));
  upload_preintegrated(std::vector<glm::vec4>(4, glm::vec4(0.0f)), 2);
  preintegration_ready_ = false;
}

void TransferTables::upload_preintegrated(const std::vector<glm::vec4>& texels, int n) {
  preintegrated_ = vk::Image(device_, {VK_IMAGE_TYPE_2D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                       {uint32_t(n), uint32_t(n), 1},
                                       VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  vk::upload_image(device_, preintegrated_, std::as_bytes(std::span(texels)));
}

bool TransferTables::ensure_preintegration() {
  if (preintegration_ready_) return false;
  preintegration_ready_ = true;
  upload_preintegrated(preintegration_table(transfer_function_), kPreintegrationTableSize);
  return true;
}

}  // namespace strata
