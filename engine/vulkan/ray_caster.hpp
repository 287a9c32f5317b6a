#pragma once
// The GPU ray caster on one logical device. It owns the compute pipeline, the transfer-function table
// and the per-frame output; bricks are added to it (each uploads only its voxels plus ghost layers)
// and rendered one dispatch each into partial images. Used from one host thread at a time.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "camera.hpp"
#include "image.hpp"
#include "partial_image.hpp"
#include "ray_cast_setup.hpp"
#include "scene.hpp"
#include "transfer_function.hpp"
#include "volume.hpp"
#include "vulkan/brick_texels.hpp"
#include "vulkan/device.hpp"
#include "vulkan/gpu_resources.hpp"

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
  RayCaster(vk::Device& device, const TransferFunction& transfer_function,
            RayCastProgram program = RayCastProgram::emission_absorption,
            VolumeStorage storage = VolumeStorage::filter_exact);
  // The whole volume as brick 0: the single-device renderer.
  RayCaster(vk::Device& device, const Volume& volume, const TransferFunction& transfer_function,
            RayCastProgram program = RayCastProgram::emission_absorption,
            VolumeStorage storage = VolumeStorage::filter_exact);
  ~RayCaster();

  // Uploads the region's resident voxels; returns the brick's handle for render_partial.
  int add_brick(const Volume& volume, const BrickRegion& region);
  int uploads() const { return uploads_; }
  int dispatches() const { return dispatches_; }

  PartialImage render_partial(int brick, const CameraRays& rays, int width, int height, Rect footprint,
                              const RenderSettings& settings, FrameTimings* timings = nullptr);
  // Both eyes of a stereo pair in one dispatch (or one eye): a partial per eye, in the eyes' order.
  std::vector<PartialImage> render_partials(int brick, std::span<const CameraRays> eyes, int width, int height,
                                            std::span<const Rect> footprints, const RenderSettings& settings,
                                            FrameTimings* timings = nullptr);
  // Brick 0 over the whole image.
  Image render(const CameraRays& rays, int width, int height, const RenderSettings& settings,
               FrameTimings* timings = nullptr);

 private:
  struct ResidentBrick;
  void create_pipelines(RayCastProgram program);
  VkPipeline pipeline_for(const ResidentBrick& brick) const;
  void ensure_output(int width, int height);
  void write_output_descriptors(const ResidentBrick& brick);
  void record(const ResidentBrick& brick, std::span<const Rect> footprints);
  void warm_up(int brick);

  vk::Device& device_;
  VolumeStorage storage_;
  vk::Image transfer_image_;
  vk::Owned<VkSampler> sampler_;
  vk::Owned<VkDescriptorSetLayout> set_layout_;
  vk::Owned<VkPipelineLayout> pipeline_layout_;
  // [0]: the whole volume, no ownership test; [1]: one brick of several (shaders/ray_cast.comp).
  vk::Owned<VkPipeline> pipelines_[2];
  bool warmed_up_[2] = {false, false};
  vk::Buffer params_;
  std::vector<std::unique_ptr<ResidentBrick>> bricks_;
  // Sized for the largest image rendered so far; a footprint uses its top-left corner.
  int output_width_ = 0, output_height_ = 0;
  vk::Image output_image_;
  vk::Buffer readback_;
  vk::Buffer sample_counts_;
  vk::CommandBuffer commands_;
  int uploads_ = 0;
  int dispatches_ = 0;
};

}  // namespace strata
