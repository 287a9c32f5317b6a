#pragma once
// The GPU ray caster on one logical device: owns the volume's 3D image, the transfer-function table,
// the compute pipeline and the per-frame output, and renders a camera view into a host Image.
#include <cstdint>

#include "camera.hpp"
#include "image.hpp"
#include "scene.hpp"
#include "transfer_function.hpp"
#include "volume.hpp"
#include "vulkan/device.hpp"
#include "vulkan/gpu_resources.hpp"
#include "ray_cast_setup.hpp"

namespace strata {

// Which compute program runs: the renderer, or the bare sampling loop it is benchmarked against.
enum class RayCastProgram { emission_absorption, sampling_loop };

struct FrameTimings {
  double render_ms = 0.0;    // submit to completion of the dispatch and the copy to host memory
  double readback_ms = 0.0;  // host copy out of the mapped buffer
  uint64_t samples = 0;      // lattice samples taken, summed over all rays
};

class RayCaster {
 public:
  RayCaster(vk::Device& device, const Volume& volume, const TransferFunction& transfer_function,
            RayCastProgram program = RayCastProgram::emission_absorption);
  Image render(const CameraRays& rays, int width, int height, const RenderSettings& settings,
               FrameTimings* timings = nullptr);

 private:
  void create_pipeline(RayCastProgram program);
  void warm_up();
  void ensure_frame_resources(int width, int height);
  void record(int width, int height);

  vk::Device& device_;
  Volume volume_info_;  // dims, type and range only; the voxels live on the GPU
  vk::Image volume_image_;
  vk::Image transfer_image_;
  vk::Owned<VkSampler> sampler_;
  vk::Owned<VkDescriptorSetLayout> set_layout_;
  vk::Owned<VkPipelineLayout> pipeline_layout_;
  vk::Owned<VkPipeline> pipeline_;
  vk::Owned<VkDescriptorPool> descriptor_pool_;
  VkDescriptorSet descriptor_set_ = VK_NULL_HANDLE;
  vk::Buffer params_;
  // Per image size:
  int frame_width_ = 0, frame_height_ = 0;
  vk::Image output_image_;
  vk::Buffer readback_;
  vk::Buffer sample_counts_;
  vk::CommandBuffer commands_;
};

}  // namespace strata
