#pragma once
// The bricks a ray caster holds on one device. A brick has one or more slots, each an image of its
// resident voxels (the brick plus ghost layers) and its occupancy grid for empty-space skipping: a
// time-varying volume keeps several steps of a brick resident (a cache, or a ring filled ahead of the
// render). Uploads go through the device's TransferQueue and are ordered by timeline points: a render
// waits on the device for its slot's upload, an upload into a slot waits on the device for the
// renders reading it.
//
// upload() may run on an uploader thread while another thread renders (the slots' points are guarded,
// and uploads go one at a time); add() and the render side are used from one thread at a time.
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"
#include "strata/render/brick_texels.hpp"
#include "strata/render/occupancy_classifier.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"
#include "strata/vk/transfer_queue.hpp"

namespace strata {

struct StoredSlot {
  vk::Image image;
  vk::Image occupancy;  // R8 per macro cell of the step uploaded
  // Guarded by the storage's lock: the uploader writes them while the renderer reads.
  vk::SyncPoint uploaded;   // transfer timeline: the texels and occupancy are in place
  vk::SyncPoint last_read;  // compute timeline: the last render that samples the images
  bool acquire_pending = false;      // the compute queue still has to take ownership (other family)
  glm::dvec2 value_range{0.0, 1.0};  // of the step uploaded (float data maps each step's own range)
};

struct StoredBrick {
  Volume info;  // dims, spacing, type and range of the whole volume; no voxels
  BrickRegion region;
  std::vector<StoredSlot> slots;
  bool whole() const { return region.voxels_lo == glm::ivec3(0) && region.voxels_hi == info.dims; }
};

// What a render reads of a slot, copied under the lock.
struct SlotState {
  vk::SyncPoint uploaded;
  glm::dvec2 value_range{0.0, 1.0};
};

// The image of one slot of a brick whose resident box is `size` voxels of `type`, stored as
// `storage`: BrickStorage makes it, and the budget's checks ask the driver what it will cost
// (vk::image_memory_bytes).
vk::ImageCreateInfo slot_image_info(VoxelType type, glm::ivec3 size, VolumeStorage storage);

class BrickStorage {
 public:
  BrickStorage(vk::Device& device, const TransferFunction& transfer_function, VolumeStorage storage,
               VkDeviceSize staging_slot_bytes);

  // A brick with `slots` empty slots; `volume` gives dims, spacing, type and range (its voxels are not
  // read). Throws InputError when the region exceeds the device's 3D image limit.
  int add(const Volume& volume, const BrickRegion& region, int slots);
  // The brick's resident voxels of `volume` (same dims and type) into `slot`: returns at once with the
  // point the upload reaches on the transfer queue. Thread-safe against rendering.
  vk::SyncPoint upload(int brick, int slot, const Volume& volume);
  // Another transfer function judges the macro cells of uploads from now on. Not while an upload runs.
  void set_transfer_function(const TransferFunction& transfer_function);
  // The slot's occupancy judged again from `volume` (the step the slot holds) and written on the
  // compute queue, blocking: the texels stay. Call only while no submitted work reads the slot.
  void reclassify(int brick, int slot, const Volume& volume);

  int size() const;
  const StoredBrick& brick(int handle) const;  // its images and region never change; its points do
  SlotState state(int brick, int slot) const;
  // Whether the compute queue must acquire the slot's images before this render (cleared: once).
  bool take_acquire(int brick, int slot);
  void mark_read(int brick, int slot, vk::SyncPoint rendered);

  std::size_t slot_bytes(int brick) const;  // device memory of one slot's voxels
  int uploads() const { return uploads_; }
  vk::UploadStats upload_stats() const;

 private:
  StoredSlot& slot_locked(int brick, int slot) const;
  vk::SyncPoint upload_occupancy(const StoredBrick& brick, const StoredSlot& slot, const Volume& volume,
                                 const vk::SyncPoint& last_read);
  vk::SyncPoint acquire_unread(const StoredSlot& slot, vk::SyncPoint released);

  vk::Device& device_;
  VolumeStorage storage_;
  std::unique_ptr<const OccupancyClassifier> classifier_;  // replaced by set_transfer_function
  std::vector<std::unique_ptr<StoredBrick>> bricks_;
  // slots_mutex_ guards the slots' points and the brick list (held briefly); transfer_mutex_ keeps
  // uploads one at a time (held for a whole upload).
  mutable std::mutex slots_mutex_;
  mutable std::mutex transfer_mutex_;
  // Declared after the bricks: destroyed first, waiting for the copies into their images.
  vk::TransferQueue transfer_;
  // The compute family's, for acquire_unread on whichever thread uploads (null: one family).
  vk::Owned<VkCommandPool> acquire_pool_;
  std::atomic<int> uploads_ = 0;
};

}  // namespace strata
