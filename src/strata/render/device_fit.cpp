#include "strata/render/device_fit.hpp"

#include <algorithm>
#include <limits>

#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/residency.hpp"
#include "strata/io/voxel_stream.hpp"
#include "strata/render/brick_storage.hpp"
#include "strata/render/brick_texels.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"

namespace strata {

namespace {

// The fewest bricks along an axis of n voxels that keep each brick, with `ghost` layers on inner
// faces, within `limit` texels: p bricks hold n + 2 * ghost * (p - 1) texels along it.
std::uint64_t bricks_along(int n, std::uint32_t limit, int ghost) {
  if (std::uint64_t(n) <= limit) return 1;
  const std::uint64_t ghosts = 2 * std::uint64_t(std::max(ghost, 0));
  if (limit <= ghosts) return std::numeric_limits<std::uint32_t>::max();
  return (std::uint64_t(n) - ghosts + (limit - ghosts) - 1) / (limit - ghosts);
}

std::string layout_text(const MultiDeviceOptions& options) {
  if (options.partition == Partition::time) return "1 per device (--partition time: each holds the whole volume)";
  std::string text = std::to_string(options.ranks * options.devices * options.bricks_per_device) + " (";
  if (options.ranks > 1) text += std::to_string(options.ranks) + " ranks x ";
  return text + "--devices " + std::to_string(options.devices) + " x --bricks-per-device " +
         std::to_string(options.bricks_per_device) + ")";
}

void check_image_limit(const vk::Instance& instance, const DeclaredVolume& volume, const MultiDeviceOptions& options,
                       const std::string& name) {
  const auto& physical = instance.physical_devices();
  std::uint32_t limit = std::numeric_limits<std::uint32_t>::max();
  for (int i = 0; i < std::max(options.devices, 1) && !physical.empty(); ++i) {
    VkPhysicalDeviceProperties properties{};
    vkGetPhysicalDeviceProperties(physical[std::size_t(i) % physical.size()].handle, &properties);
    limit = std::min(limit, properties.limits.maxImageDimension3D);
  }
  const int ghost = options.reach.ghosts;
  glm::u64vec3 need(bricks_along(volume.dims.x, limit, ghost), bricks_along(volume.dims.y, limit, ghost),
                    bricks_along(volume.dims.z, limit, ghost));
  std::uint64_t total = need.x * need.y * need.z;
  std::uint64_t have = options.partition == Partition::time
                           ? 1
                           : std::uint64_t(options.ranks) * std::uint64_t(options.devices) *
                                 std::uint64_t(options.bricks_per_device);
  if (total <= have) return;
  throw InputError(name + ": " + dims_text(volume.dims) + " voxels need bricks of at most " + std::to_string(limit) +
                   " voxels a side (the device's 3D image limit), " + std::to_string(need.x) + " x " +
                   std::to_string(need.y) + " x " + std::to_string(need.z) + " = " + std::to_string(total) +
                   " bricks at the least, but the render has " + layout_text(options) + "; use more bricks");
}

// One slot of the whole volume as device 0's driver would allocate it, padding included, so that the
// smallest budget named is one the renderer accepts. A device just for the question, made only on
// the way to refusing the render (milliseconds on lavapipe).
std::uint64_t whole_volume_slot_bytes(const vk::Instance& instance, const DeclaredVolume& volume) {
  const vk::Device device(instance, 0);
  return vk::image_memory_bytes(device, slot_image_info(volume.type, volume.dims, VolumeStorage::filter_exact));
}

void check_memory_budget(const vk::Instance& instance, const DeclaredVolume& volume, const MultiDeviceOptions& options) {
  const auto& physical = instance.physical_devices();
  if (physical.empty()) return;
  std::uint64_t budget = options.device_memory ? *options.device_memory : vk::device_local_bytes(physical.front().handle);
  std::uint64_t bytes = volume_bytes(volume.dims, VoxelType::uint8) * texel_size(volume.type, VolumeStorage::filter_exact);
  int steps = volume.steps;
  if (options.partition == Partition::time) {
    steps = 0;
    for (int rank = 0; rank < options.ranks; ++rank)
      for (int device = 0; device < options.devices; ++device) {
        auto [first, last] = time_partition_range(volume.steps, rank, options.ranks, device, options.devices);
        steps = std::max(steps, last - first);
      }
  } else {
    std::uint64_t devices = std::uint64_t(options.ranks) * std::uint64_t(std::max(options.devices, 1));
    bytes = (bytes + devices - 1) / devices;
  }
  // Some brick is at least an even share of the device's: a budget under that holds no brick at all.
  // With one brick in all (or each device holding the whole volume) the share is that brick exactly.
  const std::uint64_t per_device =
      options.partition == Partition::time ? 1 : std::uint64_t(std::max(options.bricks_per_device, 1));
  const bool exact = options.partition == Partition::time ||
                     std::uint64_t(options.ranks) * std::uint64_t(std::max(options.devices, 1)) * per_device == 1;
  std::uint64_t brick = (bytes + per_device - 1) / per_device;
  if (exact && brick > budget) brick = whole_volume_slot_bytes(instance, volume);
  check_brick_fits(brick, std::max(bytes, brick), budget, 0, !exact);
  plan_residency(options.residency, options.prefetch, std::max(steps, 1), bytes, budget, 0);  // throws if it cannot
}

}  // namespace

void check_volume_fits_devices(const vk::Instance& instance, const DeclaredVolume& volume,
                               const MultiDeviceOptions& options, const SettingNames& names) {
  const std::string name = volume.generated ? names("volume.dims") : volume.name;
  check_image_limit(instance, volume, options, name);
  check_memory_budget(instance, volume, options);
}

}  // namespace strata
