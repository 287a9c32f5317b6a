#pragma once
// Raw volume files: voxels only, no header, x fastest, little-endian.
#include <filesystem>
#include <optional>

#include <glm/glm.hpp>

#include "volume.hpp"

namespace strata {

// Reads a raw file of dims voxels of `type`. The file's size must be exactly
// dims.x * dims.y * dims.z * voxel_size(type). Float data maps `range` (lo, hi) to [0, 1]; without a
// range the values are used as they are (value_range (0, 1)). A range is for float32 only and needs
// finite lo < hi. Throws InputError naming the file for a missing or unreadable file, a wrong size,
// bad dims or range, or a NaN or infinite voxel (Strata rejects non-finite voxels at load).
Volume read_raw_volume(const std::filesystem::path& file, glm::ivec3 dims, VoxelType type,
                       std::optional<glm::dvec2> range, glm::dvec3 spacing);

}  // namespace strata
