#include "strata/render/brick_texels.hpp"

#include <cstring>
#include <stdexcept>

namespace strata {

// 8-bit data is stored as R16_UNORM (v * 257: the same normalized values, exactly). Vulkan lets a
// linear filter quantize its weights to subTexelPrecisionBits (8 on lavapipe, which does so for
// R8 but filters 16-bit formats in float): with R8 a sample could be off by 1/256 of the step between
// neighbours (up to 1e-2 in images), and bricks, whose texture coordinates round differently, would
// not add up to the single-device image. On lavapipe R16 samples as fast as R8; it costs twice the
// memory. VolumeStorage::native keeps R8 (for the bare sampling-loop baseline).
VkFormat texture_format(VoxelType type, VolumeStorage storage) {
  switch (type) {
    case VoxelType::uint8: return storage == VolumeStorage::filter_exact ? VK_FORMAT_R16_UNORM : VK_FORMAT_R8_UNORM;
    // int8 as uint8 after flipping the sign bit: (x + 128) / 255, exactly, in either storage.
    case VoxelType::int8: return storage == VolumeStorage::filter_exact ? VK_FORMAT_R16_UNORM : VK_FORMAT_R8_UNORM;
    case VoxelType::uint16: return VK_FORMAT_R16_UNORM;
    case VoxelType::int16: return VK_FORMAT_R16_UNORM;  // uploaded with the sign bit flipped
    case VoxelType::float32: return VK_FORMAT_R32_SFLOAT;
  }
  throw std::logic_error("unknown voxel type");
}

std::size_t texel_size(VoxelType type, VolumeStorage storage) {
  return voxel_size(type) == 1 && storage == VolumeStorage::filter_exact ? 2 : voxel_size(type);
}

std::size_t resident_bytes(const Volume& volume, const BrickRegion& region, VolumeStorage storage, int z_lo,
                           int z_hi) {
  glm::ivec3 size = region.resident_hi - region.resident_lo;
  return std::size_t(size.x) * std::size_t(size.y) * std::size_t(z_hi - z_lo) * texel_size(volume.type, storage);
}

namespace {

// One row of x voxels converted to its texels. int8 and int16 map their full range to [0, 1]; flipping
// the sign bit turns them into the unsigned integers that UNORM samples to exactly that value, so no
// float copy is needed.
void write_row(const std::byte* src, std::size_t count, VoxelType type, VolumeStorage storage, std::byte* dst) {
  const std::uint8_t flip8 = type == VoxelType::int8 ? 0x80u : 0u;
  if (voxel_size(type) == 1 && storage == VolumeStorage::filter_exact) {
    for (std::size_t i = 0; i < count; ++i) {
      uint16_t v = uint16_t(uint16_t(std::uint8_t(src[i]) ^ flip8) * 257u);
      std::memcpy(dst + 2 * i, &v, 2);
    }
  } else if (type == VoxelType::int8) {
    for (std::size_t i = 0; i < count; ++i) dst[i] = std::byte(std::uint8_t(src[i]) ^ flip8);
  } else if (type == VoxelType::int16) {
    for (std::size_t i = 0; i < count; ++i) {
      uint16_t v;
      std::memcpy(&v, src + 2 * i, 2);
      v ^= 0x8000u;
      std::memcpy(dst + 2 * i, &v, 2);
    }
  } else {
    std::memcpy(dst, src, count * voxel_size(type));
  }
}

}  // namespace

void write_resident_texels(const Volume& volume, const BrickRegion& region, VolumeStorage storage, int z_lo,
                           int z_hi, std::span<std::byte> out) {
  if (out.size() != resident_bytes(volume, region, storage, z_lo, z_hi))
    throw std::invalid_argument("write_resident_texels: output of the wrong size");
  glm::ivec3 size = region.resident_hi - region.resident_lo;
  std::size_t voxel = voxel_size(volume.type);
  std::size_t row = std::size_t(size.x) * texel_size(volume.type, storage);
  std::byte* dst = out.data();
  for (int z = region.resident_lo.z + z_lo; z < region.resident_lo.z + z_hi; ++z)
    for (int y = region.resident_lo.y; y < region.resident_hi.y; ++y, dst += row) {
      std::size_t index = volume.index(std::size_t(region.resident_lo.x), std::size_t(y), std::size_t(z));
      write_row(volume.voxels().data() + index * voxel, std::size_t(size.x), volume.type, storage, dst);
    }
}

}  // namespace strata
