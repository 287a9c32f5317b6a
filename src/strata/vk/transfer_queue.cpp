#include "strata/vk/transfer_queue.hpp"

#include <algorithm>
#include <chrono>

#include "strata/vk/vk_check.hpp"

namespace strata::vk {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

constexpr VkImageLayout kCopyLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
constexpr VkImageLayout kReadLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;

}  // namespace

TransferQueue::TransferQueue(Device& device, VkDeviceSize slot_bytes, int slots)
    : device_(device), slot_bytes_(slot_bytes), slots_(std::size_t(std::max(slots, 1))) {}

TransferQueue::~TransferQueue() {
  for (const Slot& slot : slots_) {
    try {
      device_.wait(slot.done);
    } catch (...) {
      // A lost device finishes nothing: the device's own teardown waits for what it can.
    }
  }
}

TransferQueue::Slot& TransferQueue::next_slot(VkDeviceSize bytes) {
  Slot& slot = slots_[next_];
  next_ = (next_ + 1) % slots_.size();
  auto start = std::chrono::steady_clock::now();
  device_.wait(slot.done);  // the host may not overwrite staging memory a copy still reads
  stats_.ring_wait_ms += ms_since(start);
  if (slot.staging.size() < bytes) {
    // Made on first use, and grown once for a slice larger than a slot: allocate rarely, since the
    // first write to fresh memory pays page faults.
    slot.staging = Buffer(device_, std::max(bytes, slot_bytes_), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                          MemoryAccess::host_mapped);
  }
  if (slot.commands.get() == VK_NULL_HANDLE) slot.commands = device_.allocate_transfer_command_buffer();
  return slot;
}

SyncPoint TransferQueue::upload(const Image& image, std::size_t slice_bytes, const SliceWriter& write,
                                std::span<const SyncPoint> after) {
  const int depth = int(image.extent().depth);
  const int per_slab = int(std::max<VkDeviceSize>(1, slot_bytes_ / std::max<std::size_t>(slice_bytes, 1)));
  const QueueChoice& queues = device_.queues();
  const bool release = queues.separate_family();
  SyncPoint last;
  for (int z = 0; z < depth; z += per_slab) {
    const int z_hi = std::min(depth, z + per_slab);
    const std::size_t bytes = std::size_t(z_hi - z) * slice_bytes;
    Slot& slot = next_slot(bytes);
    auto start = std::chrono::steady_clock::now();
    write(z, z_hi, std::span(slot.staging.mapped(), bytes));
    stats_.staging_ms += ms_since(start);

    VkCommandBuffer cb = slot.commands.get();
    slot.commands.begin();
    if (z == 0) {
      // Whatever the image held is discarded; the renders still reading it are waited for below, and
      // an earlier upload into it on this queue is ordered by the copy stage in the source scope.
      image_barrier(cb, image.get(), VK_IMAGE_LAYOUT_UNDEFINED, kCopyLayout, VK_PIPELINE_STAGE_2_COPY_BIT,
              VK_ACCESS_2_TRANSFER_WRITE_BIT,
              VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_QUEUE_FAMILY_IGNORED,
              VK_QUEUE_FAMILY_IGNORED);
    } else {
      // Slabs are disjoint, but they are separate submissions: order the writes for the validator.
      image_barrier(cb, image.get(), kCopyLayout, kCopyLayout, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
              VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_QUEUE_FAMILY_IGNORED,
              VK_QUEUE_FAMILY_IGNORED);
    }
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageOffset = {0, 0, z};
    region.imageExtent = {image.extent().width, image.extent().height, uint32_t(z_hi - z)};
    vkCmdCopyBufferToImage(cb, slot.staging.get(), image.get(), kCopyLayout, 1, &region);
    if (z_hi == depth) {
      // The compute queue waits for this submission's timeline point, which orders everything here
      // before its reads: the barrier's destination scope can stay empty (a transfer-only family
      // could not name the compute stage anyway).
      image_barrier(cb, image.get(), kCopyLayout, kReadLayout, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
              VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, release ? queues.transfer_family : VK_QUEUE_FAMILY_IGNORED,
              release ? queues.compute_family : VK_QUEUE_FAMILY_IGNORED);
    }
    slot.commands.end();
    slot.done = device_.submit_transfer(slot.commands, z == 0 ? after : std::span<const SyncPoint>{});
    last = slot.done;
    stats_.bytes += bytes;
    ++stats_.slabs;
  }
  return last;
}

void acquire_uploaded_image(VkCommandBuffer compute_commands, const Device& device, VkImage image) {
  const QueueChoice& queues = device.queues();
  if (!queues.separate_family()) return;
  image_barrier(compute_commands, image, kCopyLayout, kReadLayout, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, queues.transfer_family,
          queues.compute_family);
}

}  // namespace strata::vk
