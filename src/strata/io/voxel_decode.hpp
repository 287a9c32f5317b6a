#pragma once
// From one time step's stored bytes to the voxels a Volume holds: native byte order, float64 as
// float32, flipped axes put back, fill voxels made empty, and NaN or Inf rejected.
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/glm.hpp>

#include "strata/io/volume_file.hpp"

namespace strata {

// The volume of `info` with `bytes` (info.step_bytes() of them, in the file's order). `range` is in
// stored units (stored_range, volume_file.hpp). Integer data maps `range`, if given, to [0, 1]
// (Volume::integer_range), and else its type's full range. Float data maps `range` to [0, 1], else the header's declared range, else (for every format but a scene-described raw
// file, whose values are used as they are) the data's own min and max over non-fill voxels. Fill voxels
// become v = -1 for float data (one range width below lo: the transfer function's first point, which
// should be transparent) and the type's lowest value (v = 0) for integer data. Throws InputError naming
// info.file for a NaN or Inf voxel that is not the fill value, or a float64 beyond float32's range.
Volume decode_voxels(const VolumeFileInfo& info, std::vector<std::byte> bytes, std::optional<glm::dvec2> range);

// The host bytes reading and decoding a box of `dims` voxels of `info` holds at its peak: the stored
// bytes, and the float32 copy of float64 data (the other types are decoded in place).
std::uint64_t decode_peak_bytes(const VolumeFileInfo& info, glm::ivec3 dims);

// Voxel n of `T`s stored at `data`, read without an alignment assumption.
template <class T>
T load_voxel(const std::byte* data, std::size_t n) {
  T value;
  std::memcpy(&value, data + n * sizeof(T), sizeof(T));
  return value;
}
// The fill rule of both the decoder and a file's coarse scan (io/coarse_rows_scan.hpp): float voxels
// equal to the fill value (NaN matching NaN) are fill; an integer type has fill voxels only for a
// whole fill value it can hold, and they become its lowest value (v = 0).
template <class T>
std::optional<T> integer_fill(const std::optional<double>& fill) {
  if (!fill || *fill != std::floor(*fill) || *fill < double(std::numeric_limits<T>::lowest()) ||
      *fill > double(std::numeric_limits<T>::max()))
    return std::nullopt;
  return T(*fill);
}
template <class T>
bool is_float_fill(T value, const std::optional<double>& fill) {
  if constexpr (std::is_integral_v<T>) return fill && double(value) == *fill;  // int32 and uint32, read as float
  else return fill && (std::isnan(*fill) ? std::isnan(value) : value == T(*fill));
}
// int32 and uint32 are read as float32, which holds every integer of magnitude up to 2^24 exactly.
inline constexpr double float32_exact_integers = 16777216.0;
// The error for such a voxel beyond 2^24: "WHERE: voxel (1, 2, 3) is 16777217, which float32 (how
// Strata holds int32 data) cannot hold exactly".
InputError inexact_integer_voxel(const std::string& where, glm::ivec3 position, double value);

// The steps of decode_voxels that a reader of part of a file (region_reader.hpp) repeats on its box.
void to_native_order(std::vector<std::byte>& data, std::size_t size, ByteOrder order);
// Reverses the order of elements of `size` bytes along each flipped axis of a dims box, in place.
void flip_axes(std::vector<std::byte>& data, glm::ivec3 dims, glm::bvec3 flipped, std::size_t size);
// The stored values of float data that map to [0, 1], by the rule above, given the data's own [lo, hi] over
// non-fill voxels (lo > hi when every voxel is fill).
glm::dvec2 float_value_range(const VolumeFileInfo& info, double lo, double hi, const std::optional<glm::dvec2>& range);

}  // namespace strata
