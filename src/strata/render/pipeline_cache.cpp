#include "strata/render/pipeline_cache.hpp"

#include "strata/shaders/embedded_shaders.hpp"
#include "strata/vk/compute_pipeline.hpp"

namespace strata {

PipelineCache::PipelineCache(const vk::Device& device, RayCastProgram program)
    : device_(device.get()),
      program_(program),
      set_layout_(vk::make_descriptor_set_layout(device_, kRayCastBindings)),
      layout_(vk::make_pipeline_layout(device_, set_layout_.get())) {}

unsigned PipelineCache::variant(bool bricked, const RenderSettings& settings) {
  auto bit = [](bool on, unsigned constant) { return on ? 1u << constant : 0u; };
  return bit(bricked, STRATA_CONSTANT_BRICKED) | bit(settings.skipping, STRATA_CONSTANT_SKIPPING) |
         bit(settings.shading, STRATA_CONSTANT_SHADING) | bit(settings.preintegration, STRATA_CONSTANT_PREINTEGRATION) |
         bit(settings.filter == Filter::cubic, STRATA_CONSTANT_CUBIC) | bit(settings.max_level > 0, STRATA_CONSTANT_ADAPTIVE) |
         bit(settings.clip.active(), STRATA_CONSTANT_CLIPPING);
}

VkPipeline PipelineCache::pipeline(unsigned variant) {
  vk::Owned<VkPipeline>& pipeline = pipelines_[variant];
  if (pipeline) return pipeline.get();
  const bool renderer = program_ == RayCastProgram::emission_absorption;
  std::span<const uint32_t> code = renderer ? shaders::ray_cast() : shaders::sampling_loop();
  constexpr uint32_t kConstants = STRATA_CONSTANT_COUNT;
  VkBool32 constants[kConstants];
  VkSpecializationMapEntry entries[kConstants];
  for (uint32_t i = 0; i < kConstants; ++i) {
    constants[i] = (variant >> i) & 1u;
    entries[i] = {i, uint32_t(i * sizeof(VkBool32)), sizeof(VkBool32)};
  }
  VkSpecializationInfo specialization{kConstants, entries, sizeof(constants), constants};
  pipeline = vk::make_compute_pipeline(device_, layout_.get(), code, renderer ? &specialization : nullptr);
  return pipeline.get();
}

}  // namespace strata
