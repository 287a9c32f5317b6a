#pragma once
// A brick's resident voxels as the device stores them: tightly packed (x fastest), in the texture
// format ray_caster.cpp chooses. Written straight into staging memory, so an upload costs one host
// copy of the voxels, not two.
#include <cstddef>
#include <span>

#include <vulkan/vulkan.h>

#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/volume.hpp"

namespace strata {

// How voxels are stored on the device: filter_exact widens 8-bit data to 16 bits so that filtering
// is exact on every driver (see brick_texels.cpp); native keeps the data's own width.
enum class VolumeStorage { filter_exact, native };

VkFormat texture_format(VoxelType type, VolumeStorage storage);
std::size_t texel_size(VoxelType type, VolumeStorage storage);

// Bytes of z-slices [z_lo, z_hi) of the region's resident box (slices counted from resident_lo.z).
std::size_t resident_bytes(const Volume& volume, const BrickRegion& region, VolumeStorage storage, int z_lo,
                           int z_hi);
// Writes those slices into `out` (resident_bytes long).
void write_resident_texels(const Volume& volume, const BrickRegion& region, VolumeStorage storage, int z_lo,
                           int z_hi, std::span<std::byte> out);

}  // namespace strata
