#pragma once
// Uploads on a device's transfer queue (vulkan/queue_selection.hpp) through a ring of staging buffers
// in host-visible memory. An image is copied in z-slabs, one ring slot each, so the host writes the
// next slab while the copy engine moves the last one, and a large volume never needs a staging buffer
// of its own size. Ordering is by timeline semaphores only: a slab waits for the ring slot's previous
// copy on the host, an upload waits on the device for the renders that still read the image, and the
// compute queue waits on the device for the upload's point.
//
// Queue-family ownership: when the transfer queue is of another family, the upload ends with a release
// to the compute family and the compute queue must record acquire_uploaded_image before sampling.
// Overwriting needs no transfer back: the old contents are discarded (VK_IMAGE_LAYOUT_UNDEFINED).
//
// A TransferQueue is used by one host thread at a time (the uploader); the device's submit is thread-safe.
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"

namespace strata::vk {

struct UploadStats {
  std::size_t bytes = 0;      // texels copied into images
  int slabs = 0;              // staging-ring submissions
  double staging_ms = 0.0;    // host time writing texels into staging memory
  double ring_wait_ms = 0.0;  // host time waiting for a ring slot to be free again
};

// Fills z-slices [z_lo, z_hi) of the image's texels into `out`.
using SliceWriter = std::function<void(int z_lo, int z_hi, std::span<std::byte> out)>;

class TransferQueue {
 public:
  static constexpr VkDeviceSize default_slot_bytes = VkDeviceSize(4) << 20;
  static constexpr int default_slots = 3;

  explicit TransferQueue(Device& device, VkDeviceSize slot_bytes = default_slot_bytes, int slots = default_slots);
  // Waits for the copies still reading its staging memory and command buffers.
  ~TransferQueue();
  TransferQueue(const TransferQueue&) = delete;
  TransferQueue& operator=(const TransferQueue&) = delete;

  // Overwrites the whole of `image` (created with TRANSFER_DST usage), slice_bytes per z-slice, once
  // every point of `after` is reached. Returns the point after which the image is in
  // SHADER_READ_ONLY_OPTIMAL with its texels visible to whoever waits for it. The host returns as soon
  // as the last slab is submitted.
  SyncPoint upload(const Image& image, std::size_t slice_bytes, const SliceWriter& write,
                   std::span<const SyncPoint> after = {});

  const UploadStats& stats() const { return stats_; }
  bool releases_ownership() const { return device_.queues().separate_family(); }

 private:
  struct Slot {
    Buffer staging;
    CommandBuffer commands;
    SyncPoint done;  // the last copy out of this slot
  };
  Slot& next_slot(VkDeviceSize bytes);

  Device& device_;
  VkDeviceSize slot_bytes_;
  std::vector<Slot> slots_;
  std::size_t next_ = 0;
  UploadStats stats_;
};

// The compute queue's half of a queue-family ownership transfer; records nothing when the transfer
// queue is of the compute family.
void acquire_uploaded_image(VkCommandBuffer compute_commands, const Device& device, VkImage image);

}  // namespace strata::vk
