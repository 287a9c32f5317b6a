#include "strata/render/brick_storage.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

#include "strata/core/errors.hpp"

namespace strata {

BrickStorage::BrickStorage(vk::Device& device, const TransferFunction& transfer_function, VolumeStorage storage,
                           VkDeviceSize staging_slot_bytes)
    : device_(device),
      storage_(storage),
      classifier_(std::make_unique<const OccupancyClassifier>(transfer_function)),
      transfer_(device, staging_slot_bytes) {
  if (transfer_.releases_ownership()) acquire_pool_ = vk::make_command_pool(device.get(), device.compute_family());
}

void BrickStorage::set_transfer_function(const TransferFunction& transfer_function) {
  std::lock_guard one_upload_at_a_time(transfer_mutex_);
  classifier_ = std::make_unique<const OccupancyClassifier>(transfer_function);
}

// The occupancy's old contents are discarded (the barrier from UNDEFINED), so no queue family has to
// hand it over: the compute queue writes it where it reads it.
void BrickStorage::reclassify(int brick_handle, int slot_index, const Volume& volume) {
  std::lock_guard one_upload_at_a_time(transfer_mutex_);
  const StoredBrick& brick = this->brick(brick_handle);  // its images and region never change
  const std::vector<std::uint8_t> occupancy = classifier_->classify(volume, brick.region);
  vk::upload_image(device_, brick.slots.at(std::size_t(slot_index)).occupancy, std::as_bytes(std::span(occupancy)));
}

vk::ImageCreateInfo slot_image_info(VoxelType type, glm::ivec3 size, VolumeStorage storage) {
  return {VK_IMAGE_TYPE_3D, texture_format(type, storage), {uint32_t(size.x), uint32_t(size.y), uint32_t(size.z)},
          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::volume};
}

int BrickStorage::add(const Volume& volume, const BrickRegion& region, int slots) {
  uint32_t max_3d = device_.limits().maxImageDimension3D;
  glm::ivec3 size = region.resident_hi - region.resident_lo;
  if (uint32_t(glm::max(size.x, glm::max(size.y, size.z))) > max_3d)
    throw InputError("volume: a brick of " + std::to_string(size.x) + "x" + std::to_string(size.y) + "x" +
                     std::to_string(size.z) + " exceeds this device's 3D image limit of " + std::to_string(max_3d) +
                     " (use more bricks)");
  auto brick = std::make_unique<StoredBrick>();
  brick->info = shape_of(volume);
  brick->region = region;
  brick->slots.resize(std::size_t(std::max(slots, 1)));
  for (StoredSlot& slot : brick->slots) {
    slot.image = vk::Image(device_, slot_image_info(volume.type, size, storage_));
    slot.occupancy = vk::Image(device_, {VK_IMAGE_TYPE_3D, VK_FORMAT_R8_UNORM, OccupancyClassifier::extent(region),
                                         VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  }
  std::lock_guard lock(slots_mutex_);
  bricks_.push_back(std::move(brick));
  return int(bricks_.size()) - 1;
}

int BrickStorage::size() const {
  std::lock_guard lock(slots_mutex_);
  return int(bricks_.size());
}

const StoredBrick& BrickStorage::brick(int handle) const {
  std::lock_guard lock(slots_mutex_);
  return *bricks_.at(std::size_t(handle));
}

StoredSlot& BrickStorage::slot_locked(int brick, int slot) const {
  return bricks_.at(std::size_t(brick))->slots.at(std::size_t(slot));
}

SlotState BrickStorage::state(int brick, int slot) const {
  std::lock_guard lock(slots_mutex_);
  const StoredSlot& s = slot_locked(brick, slot);
  return {s.uploaded, s.value_range};
}

bool BrickStorage::take_acquire(int brick, int slot) {
  std::lock_guard lock(slots_mutex_);
  return std::exchange(slot_locked(brick, slot).acquire_pending, false);
}

void BrickStorage::mark_read(int brick, int slot, vk::SyncPoint rendered) {
  std::lock_guard lock(slots_mutex_);
  slot_locked(brick, slot).last_read = rendered;
}

std::size_t BrickStorage::slot_bytes(int handle) const {
  const StoredBrick& b = brick(handle);
  glm::ivec3 size = b.region.resident_hi - b.region.resident_lo;
  return resident_bytes(b.info, b.region, storage_, 0, size.z);
}

vk::SyncPoint BrickStorage::upload(int brick_handle, int slot_index, const Volume& volume) {
  std::lock_guard one_upload_at_a_time(transfer_mutex_);
  const StoredBrick* brick;
  vk::SyncPoint last_read, released;
  bool unread = false;
  {
    std::lock_guard lock(slots_mutex_);
    brick = bricks_.at(std::size_t(brick_handle)).get();
    StoredSlot& s = slot_locked(brick_handle, slot_index);
    last_read = s.last_read;
    released = s.uploaded;
    unread = std::exchange(s.acquire_pending, false);
  }
  if (unread) last_read = acquire_unread(brick->slots[std::size_t(slot_index)], released);
  if (volume.dims != brick->info.dims || volume.type != brick->info.type)
    throw std::invalid_argument("RayCaster::upload: a volume of other dims or type than the brick's");
  const BrickRegion region = brick->region;
  const StoredSlot& slot = brick->slots[std::size_t(slot_index)];  // its images: fixed since add()
  const std::size_t slice = resident_bytes(volume, region, storage_, 0, 1);
  transfer_.upload(
      slot.image, slice,
      [&](int z_lo, int z_hi, std::span<std::byte> out) {
        write_resident_texels(volume, region, storage_, z_lo, z_hi, out);
      },
      std::span(&last_read, 1));
  vk::SyncPoint done = upload_occupancy(*brick, slot, volume, last_read);
  {
    std::lock_guard lock(slots_mutex_);
    StoredSlot& s = slot_locked(brick_handle, slot_index);
    s.uploaded = done;
    s.acquire_pending = transfer_.releases_ownership();
    s.value_range = volume.value_range;
  }
  ++uploads_;
  return done;
}

// Classified on the uploading thread, after the texels' copies are submitted so the copy engine works
// meanwhile. Uploaded on the same transfer queue as the texels: its point comes after theirs on the
// queue's timeline, so one wait covers both.
vk::SyncPoint BrickStorage::upload_occupancy(const StoredBrick& brick, const StoredSlot& slot, const Volume& volume,
                                             const vk::SyncPoint& last_read) {
  std::vector<std::uint8_t> occupancy = classifier_->classify(volume, brick.region);
  VkExtent3D cells = slot.occupancy.extent();
  std::size_t slice = std::size_t(cells.width) * std::size_t(cells.height);
  return transfer_.upload(
      slot.occupancy, slice,
      [&](int z_lo, int z_hi, std::span<std::byte> out) {
        std::memcpy(out.data(), occupancy.data() + std::size_t(z_lo) * slice, std::size_t(z_hi - z_lo) * slice);
      },
      std::span(&last_read, 1));
}

// A slot released to the compute family that no render acquired (playback skipped its step, or a
// frame was cancelled) is acquired before it is released again: Vulkan pairs every release with an
// acquire, and validation reports a second release over an unmatched one. Recorded on a pool of its
// own (uploads run on the uploader thread too); the host waits, so the buffer can go: a rare path.
vk::SyncPoint BrickStorage::acquire_unread(const StoredSlot& slot, vk::SyncPoint released) {
  vk::CommandBuffer commands(device_.get(), acquire_pool_.get());
  commands.begin();
  vk::acquire_uploaded_image(commands.get(), device_, slot.image.get());
  vk::acquire_uploaded_image(commands.get(), device_, slot.occupancy.get());
  commands.end();
  const vk::SyncPoint acquired = device_.submit(commands, std::span(&released, 1));
  device_.wait(acquired);
  return acquired;
}

vk::UploadStats BrickStorage::upload_stats() const {
  std::lock_guard lock(transfer_mutex_);
  return transfer_.stats();
}

}  // namespace strata
