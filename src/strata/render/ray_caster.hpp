#pragma once
// The GPU ray caster on one logical device. It owns the compute pipeline, the transfer-function table,
// the per-frame output and the device's TransferQueue; bricks are added to it (each holds only its
// voxels plus ghost layers) and rendered one dispatch each into partial images.
//
// A brick has one or more slots, each an image of the brick's resident voxels: a time-varying volume
// keeps several time steps of a brick resident (a cache, or a ring being filled ahead of the render).
// Uploads go through the transfer queue and are ordered by timeline semaphores: a render waits on the
// device for its slot's upload, an upload into a slot waits on the device for the renders reading it.
// upload() may run on an uploader thread while another thread renders; everything else is used from
// one host thread at a time.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "strata/core/camera.hpp"
#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/partition/transparency.hpp"
#include "strata/core/volume.hpp"
#include "strata/render/brick_texels.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"
#include "strata/vk/transfer_queue.hpp"

namespace strata {

// Which compute program runs: the renderer, or the bare sampling loop it is benchmarked against.
enum class RayCastProgram { emission_absorption, sampling_loop };


struct FrameTimings {
  double upload_wait_ms = 0.0;  // the render waited this long for its slot's upload to finish
  double render_ms = 0.0;    // submit to completion of the dispatch and the copy to host memory
  double readback_ms = 0.0;  // host copy out of the mapped buffer
  uint64_t samples = 0;      // lattice samples taken, summed over all rays
};

class RayCaster {
 public:
  // `staging_slot_bytes`: the size of each slot of the transfer queue's staging ring (a test makes it
  // small, so that one brick is many slabs).
  RayCaster(vk::Device& device, const TransferFunction& transfer_function,
            RayCastProgram program = RayCastProgram::emission_absorption,
            VolumeStorage storage = VolumeStorage::filter_exact,
            VkDeviceSize staging_slot_bytes = vk::TransferQueue::default_slot_bytes);
  // The whole volume as brick 0: the single-device renderer.
  RayCaster(vk::Device& device, const Volume& volume, const TransferFunction& transfer_function,
            RayCastProgram program = RayCastProgram::emission_absorption,
            VolumeStorage storage = VolumeStorage::filter_exact);
  ~RayCaster();

  // Uploads the region's resident voxels into slot 0 of a new brick; returns the brick's handle.
  int add_brick(const Volume& volume, const BrickRegion& region);
  // A brick with `slots` empty slots; `volume` gives dims, spacing, type and range (its voxels are not
  // read). Upload into a slot before rendering from it.
  int add_brick(const Volume& volume, const BrickRegion& region, int slots);
  // The brick's resident voxels of `volume` (same dims and type as the brick's) into `slot`: returns at
  // once with the point the upload reaches on the transfer queue. Thread-safe against rendering.
  vk::SyncPoint upload(int brick, int slot, const Volume& volume);
  // Device memory of one slot of the brick, in bytes.
  std::size_t slot_bytes(int brick) const;
  int uploads() const { return uploads_; }
  int dispatches() const { return dispatches_; }
  vk::UploadStats upload_stats() const;
  // Compiles the brick's pipeline with a one-pixel render from `slot` (lavapipe compiles at the first
  // dispatch): start-up pays for it, not the first frame. Done by render_partials when not done before.
  void warm_up(int brick, int slot = 0);
  // The same for the pipeline variant that `settings` select (skipping, ...).
  void warm_up(int brick, int slot, const RenderSettings& settings);

  PartialImage render_partial(int brick, const CameraRays& rays, int width, int height, Rect footprint,
                              const RenderSettings& settings, FrameTimings* timings = nullptr);
  // Both eyes of a stereo pair in one dispatch (or one eye): a partial per eye, in the eyes' order.
  std::vector<PartialImage> render_partials(int brick, std::span<const CameraRays> eyes, int width, int height,
                                            std::span<const Rect> footprints, const RenderSettings& settings,
                                            FrameTimings* timings = nullptr);
  std::vector<PartialImage> render_partials(int brick, int slot, std::span<const CameraRays> eyes, int width,
                                            int height, std::span<const Rect> footprints,
                                            const RenderSettings& settings, FrameTimings* timings = nullptr);
  // Brick 0 over the whole image.
  Image render(const CameraRays& rays, int width, int height, const RenderSettings& settings,
               FrameTimings* timings = nullptr);

 private:
  struct BrickSlot;
  struct ResidentBrick;
  void create_pipelines(RayCastProgram program);
  // Bits of the specialization constants a render needs: bit 0 bricked, bit 1 skipping, bit 2 shading,
  // bit 3 pre-integration, bit 4 cubic filter.
  unsigned pipeline_variant(const ResidentBrick& brick, const RenderSettings& settings) const;
  VkPipeline pipeline(unsigned variant);
  void ensure_output(int width, int height);
  void write_output_descriptors(const BrickSlot& slot);
  void create_preintegration_image(const std::vector<glm::vec4>& texels, int n);
  void ensure_preintegration();
  void write_preintegration_descriptor(const BrickSlot& slot);
  void record(VkPipeline pipeline, const BrickSlot& slot, std::span<const Rect> footprints, bool acquire);
  vk::SyncPoint upload_occupancy(const ResidentBrick& brick, BrickSlot& slot, const Volume& volume,
                                 const vk::SyncPoint& last_read);

  vk::Device& device_;
  VolumeStorage storage_;
  vk::Image transfer_image_;
  vk::Owned<VkSampler> sampler_;
  vk::Owned<VkDescriptorSetLayout> set_layout_;
  vk::Owned<VkPipelineLayout> pipeline_layout_;
  // By pipeline_variant(), created at first use: a scene pays only for the variants it renders with.
  static constexpr unsigned kVariants = 1u << STRATA_CONSTANT_COUNT;
  RayCastProgram program_;
  vk::Owned<VkPipeline> pipelines_[kVariants];
  bool warmed_up_[kVariants] = {};
  TransferFunction transfer_function_;
  // Classifies macro cells at upload (read-only after construction, so uploader threads may use it).
  const Transparency transparency_;
  vk::Image preintegration_image_;  // 2D, kPreintegrationTableSize^2 (preintegration.hpp) once ready
  bool preintegration_ready_ = false;
  vk::Buffer params_;
  std::vector<std::unique_ptr<ResidentBrick>> bricks_;
  // Sized for the largest image rendered so far; a footprint uses its top-left corner.
  int output_width_ = 0, output_height_ = 0;
  vk::Image output_image_;
  vk::Buffer readback_;
  vk::Buffer sample_counts_;
  vk::CommandBuffer commands_;
  // slots_mutex_ guards the slots' points between an uploader thread and the renderer (held briefly);
  // transfer_mutex_ keeps uploads one at a time (held for a whole upload).
  mutable std::mutex slots_mutex_;
  mutable std::mutex transfer_mutex_;
  vk::TransferQueue transfer_;
  std::atomic<int> uploads_ = 0;
  int dispatches_ = 0;
};

}  // namespace strata
