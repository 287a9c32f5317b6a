#pragma once
// The GPU ray caster on one logical device: bricks are added to it (each holds only its voxels plus
// ghost layers) and rendered, one dispatch each, into partial images. It composes the parts a render
// goes through:
//   BrickStorage         the bricks' slots (voxels and occupancy) and uploads on the transfer queue,
//                        classifying macro cells as each step is uploaded (OccupancyClassifier);
//   TransferTables       the transfer function's tables and sampler;
//   PipelineCache        the descriptor set layout and a pipeline per variant, compiled at first use;
//   SlotBindings         a descriptor set per slot;
//   BrickDispatch        the frame's outputs, a device's bricks submitted at once, read-back.
//
// render_bricks submits several bricks at once, each waiting on the device for its own upload, and
// waits on the host once. upload() may run on an
// uploader thread while another thread renders; everything else is used from one host thread at a
// time.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "strata/core/camera.hpp"
#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"
#include "strata/partition/sample_levels.hpp"
#include "strata/render/brick_dispatch.hpp"
#include "strata/render/brick_storage.hpp"
#include "strata/render/brick_texels.hpp"
#include "strata/render/pipeline_cache.hpp"
#include "strata/render/slot_bindings.hpp"
#include "strata/render/transfer_tables.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/transfer_queue.hpp"

namespace strata {

struct FrameTimings {
  double upload_wait_ms = 0.0;  // the render waited this long for its slots' uploads to finish
  double render_ms = 0.0;    // submit to completion of the dispatches and the copies to host memory
  double readback_ms = 0.0;  // host copy out of the mapped buffer
  uint64_t samples = 0;      // lattice samples taken, summed over all rays
};

// One brick of a render_bricks call: its slot, and a rectangle per eye.
struct BrickJob {
  int brick = 0;
  int slot = 0;
  std::span<const Rect> footprints;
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

  // Uploads the region's resident voxels into slot 0 of a new brick; returns the brick's handle.
  int add_brick(const Volume& volume, const BrickRegion& region);
  // A brick with `slots` empty slots; `volume` gives dims, spacing, type and range (its voxels are not
  // read). Upload into a slot before rendering from it.
  int add_brick(const Volume& volume, const BrickRegion& region, int slots);
  // The brick's resident voxels of `volume` (same dims and type as the brick's) into `slot`: returns at
  // once with the point the upload reaches on the transfer queue. Thread-safe against rendering.
  vk::SyncPoint upload(int brick, int slot, const Volume& volume) { return storage_.upload(brick, slot, volume); }
  // Device memory of one slot of the brick, in bytes.
  std::size_t slot_bytes(int brick) const { return storage_.slot_bytes(brick); }
  int uploads() const { return storage_.uploads(); }
  int dispatches() const { return dispatches_; }
  vk::UploadStats upload_stats() const { return storage_.upload_stats(); }
  // Adaptive sampling's global level grid (partition/sample_levels.hpp), the same for every brick and
  // device; a render with max_level > 0 needs one (else InputError). Call between frames (it waits
  // for this device's last frame, uploads, and rewrites every slot's descriptors).
  void set_sample_levels(const SampleLevelGrid& grid);
  // The grid of `volume`, which holds every voxel, built and set.
  void set_sample_levels(const Volume& volume);
  bool has_sample_levels() const { return has_levels_; }

  // Another transfer function, without uploading any brick again: new tables, and each slot's
  // occupancy judged again from `step_of(brick, slot)`, the voxels the slot holds (null: the slot
  // holds nothing yet). The sample-level grid is dropped (it was judged against the old function):
  // set a new one before a render with max_level > 0. Call between frames; it waits for this
  // device's last frame.
  using SlotVoxels = std::function<std::shared_ptr<const Volume>(int brick, int slot)>;
  void set_transfer_function(const TransferFunction& transfer_function, const SlotVoxels& step_of);

  // Compiles the brick's pipeline with a one-pixel render from `slot` (lavapipe compiles at the first
  // dispatch): start-up pays for it, not the first frame. Done by the renders when not done before.
  void warm_up(int brick, int slot = 0);
  // The same for the pipeline variant that `settings` select (skipping, ...).
  void warm_up(int brick, int slot, const RenderSettings& settings);

  // Every job's brick submitted at once, the host waiting once: per job, a partial per eye, in the
  // eyes' order (a job whose rectangles are all empty is not dispatched).
  std::vector<std::vector<PartialImage>> render_bricks(std::span<const BrickJob> jobs,
                                                       std::span<const CameraRays> eyes, int width, int height,
                                                       const RenderSettings& settings,
                                                       FrameTimings* timings = nullptr);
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
  DispatchJob dispatch_job(const BrickJob& job, std::span<const CameraRays> eyes, int width, int height,
                           const RenderSettings& settings);
  std::vector<DispatchResult> run(std::span<const BrickJob> jobs, std::span<DispatchJob> dispatched,
                                  FrameTimings& timings);
  double wait_for_uploads(std::span<const DispatchJob> jobs) const;
  void take_ownership(const BrickJob& job, DispatchJob& dispatched);
  void upload_levels(const SampleLevelGrid& grid);

  vk::Device& device_;
  TransferTables tables_;
  PipelineCache pipelines_;
  BrickStorage storage_;
  TransferFunction transfer_function_;
  vk::Image levels_;  // R32G32 per global macro cell; a 1 x 1 x 1 stand-in until set
  bool has_levels_ = false;
  glm::ivec3 level_cells_{1};  // the grid's cells: a volume of other dims is refused
  SlotBindings bindings_;
  BrickDispatch dispatch_;  // declared last: destroyed first, after its last submission is done
  bool warmed_up_[PipelineCache::kVariants] = {};
  int dispatches_ = 0;
};

}  // namespace strata
