#pragma once
// From one time step's stored bytes to the voxels a Volume holds: native byte order, float64 as
// float32, flipped axes put back, fill voxels made empty, and NaN or Inf rejected.
#include <cstddef>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "strata/io/volume_file.hpp"

namespace strata {

// The volume of `info` with `bytes` (info.step_bytes() of them, in the file's order). Float data maps
// `range` to [0, 1], else the header's declared range, else (for every format but a scene-described raw
// file, whose values are used as they are) the data's own min and max over non-fill voxels. Fill voxels
// become v = -1 for float data (one range width below lo: the transfer function's first point, which
// should be transparent) and the type's lowest value (v = 0) for integer data. Throws InputError naming
// info.file for a NaN or Inf voxel that is not the fill value, or a float64 beyond float32's range.
Volume decode_voxels(const VolumeFileInfo& info, std::vector<std::byte> bytes, std::optional<glm::dvec2> range);

// The host bytes reading and decoding a box of `dims` voxels of `info` holds at its peak: the stored
// bytes, and the float32 copy of float64 data (the other types are decoded in place).
std::uint64_t decode_peak_bytes(const VolumeFileInfo& info, glm::ivec3 dims);

// The steps of decode_voxels that a reader of part of a file (region_reader.hpp) repeats on its box.
void to_native_order(std::vector<std::byte>& data, std::size_t size, ByteOrder order);
// Reverses the order of elements of `size` bytes along each flipped axis of a dims box, in place.
void flip_axes(std::vector<std::byte>& data, glm::ivec3 dims, glm::bvec3 flipped, std::size_t size);
// The values of float data that map to [0, 1], by the rule above, given the data's own [lo, hi] over
// non-fill voxels (lo > hi when every voxel is fill).
glm::dvec2 float_value_range(const VolumeFileInfo& info, double lo, double hi, const std::optional<glm::dvec2>& range);

}  // namespace strata
