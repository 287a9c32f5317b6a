#include "strata/io/voxel_decode.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "strata/io/reader_support.hpp"
#include "strata/core/errors.hpp"

namespace strata {

namespace {

ByteOrder native_order() { return std::endian::native == std::endian::big ? ByteOrder::big : ByteOrder::little; }

glm::ivec3 voxel_position(std::size_t index, glm::ivec3 dims) {
  std::size_t nx = std::size_t(dims.x), ny = std::size_t(dims.y);
  return {int(index % nx), int(index / nx % ny), int(index / (nx * ny))};
}

struct FloatScan {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  std::size_t fills = 0;
};


// Voxels that fail renderable_voxel (volume.hpp) are refused; a declared fill value is empty space instead.
template <class T>
FloatScan scan_floats(const VolumeFileInfo& info, const std::vector<std::byte>& data) {
  FloatScan scan;
  const std::size_t count = data.size() / sizeof(T);
  for (std::size_t i = 0; i < count; ++i) {
    T value = load_voxel<T>(data.data(), i);
    if (is_float_fill(value, info.fill_value)) {
      ++scan.fills;
      continue;
    }
    if (!renderable_voxel(double(value)))
      throw unrenderable_voxel(info.file.string(), voxel_position(i, info.dims), double(value));
    if (std::is_integral_v<T> && std::abs(double(value)) > float32_exact_integers)
      throw inexact_integer_voxel(info.file.string(), voxel_position(i, info.dims), double(value));
    scan.lo = std::min(scan.lo, double(value));
    scan.hi = std::max(scan.hi, double(value));
  }
  return scan;
}

glm::dvec2 float_range(const VolumeFileInfo& info, const FloatScan& scan, const std::optional<glm::dvec2>& range) {
  return float_value_range(info, scan.lo, scan.hi, range);
}

// Data of float32's size (float32, int32, uint32) is rewritten in place: a volume may be most of the
// memory there is.
template <class T>
std::vector<std::byte> to_float32(const VolumeFileInfo& info, std::vector<std::byte>& data, float empty) {
  constexpr bool in_place = sizeof(T) == sizeof(float);
  const std::size_t count = data.size() / sizeof(T);
  std::vector<std::byte> converted;
  if constexpr (!in_place) converted.resize(count * sizeof(float));
  std::byte* out = in_place ? data.data() : converted.data();
  for (std::size_t i = 0; i < count; ++i) {
    T value = load_voxel<T>(data.data(), i);
    float f = is_float_fill(value, info.fill_value) ? empty : float(value);
    std::memcpy(out + i * sizeof(float), &f, sizeof(float));
  }
  return in_place ? std::move(data) : std::move(converted);
}

template <class T>
void fill_integers(const VolumeFileInfo& info, std::vector<std::byte>& data) {
  const std::optional<T> fill = integer_fill<T>(info.fill_value);
  if (!fill) return;
  const T lowest = std::numeric_limits<T>::lowest();
  for (std::size_t i = 0; i < data.size() / sizeof(T); ++i)
    if (load_voxel<T>(data.data(), i) == *fill) std::memcpy(data.data() + i * sizeof(T), &lowest, sizeof(T));
}

template <class T>
void decode_floats(Volume& volume, const VolumeFileInfo& info, std::vector<std::byte>& bytes,
                   const std::optional<glm::dvec2>& range) {
  FloatScan scan = scan_floats<T>(info, bytes);
  volume.value_range = float_range(info, scan, range);
  double width = volume.value_range.y - volume.value_range.x;
  volume.data = to_float32<T>(info, bytes, float(volume.value_range.x - width));
}

}  // namespace

InputError inexact_integer_voxel(const std::string& where, glm::ivec3 position, double value) {
  return InputError(where + ": voxel (" + std::to_string(position.x) + ", " + std::to_string(position.y) + ", " +
                    std::to_string(position.z) + ") is " + std::to_string(std::int64_t(value)) +
                    ", which float32 (how Strata holds 32-bit integer data) cannot hold exactly: beyond +-2^24");
}

std::uint64_t decode_peak_bytes(const VolumeFileInfo& info, glm::ivec3 dims) {
  std::uint64_t voxels = volume_bytes(dims, VoxelType::uint8);
  std::uint64_t copy = info.stored_type == StoredType::float64 ? voxels * voxel_size(VoxelType::float32) : 0;
  return voxels * stored_size(info.stored_type) + copy;
}

void to_native_order(std::vector<std::byte>& data, std::size_t size, ByteOrder order) {
  if (size == 1 || order == native_order()) return;
  for (std::size_t i = 0; i + size <= data.size(); i += size) std::reverse(data.begin() + i, data.begin() + i + size);
}

void flip_axes(std::vector<std::byte>& data, glm::ivec3 dims, glm::bvec3 flipped, std::size_t size) {
  std::size_t nx = std::size_t(dims.x), ny = std::size_t(dims.y), nz = std::size_t(dims.z);
  auto swap_voxels = [&](std::size_t a, std::size_t b) {
    std::swap_ranges(data.begin() + a * size, data.begin() + (a + 1) * size, data.begin() + b * size);
  };
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t x = 0; x < nx; ++x) {
        std::size_t fx = flipped.x ? nx - 1 - x : x, fy = flipped.y ? ny - 1 - y : y, fz = flipped.z ? nz - 1 - z : z;
        std::size_t from = x + nx * (y + ny * z), to = fx + nx * (fy + ny * fz);
        if (from < to) swap_voxels(from, to);
      }
}

glm::dvec2 float_value_range(const VolumeFileInfo& info, double lo, double hi, const std::optional<glm::dvec2>& range) {
  if (range) return *range;
  if (info.value_range) return stored_range(info, *info.value_range);
  // A scene-described raw file keeps its documented meaning: values are used as they are.
  if (info.format == FileFormat::raw || lo > hi) return {0.0, 1.0};
  return hi > lo ? glm::dvec2(lo, hi) : glm::dvec2(lo, lo + 1.0);
}

Volume decode_voxels(const VolumeFileInfo& info, std::vector<std::byte> bytes, std::optional<glm::dvec2> range) {
  const std::size_t size = stored_size(info.stored_type);
  to_native_order(bytes, size, info.data.byte_order);
  if (glm::any(info.flipped)) flip_axes(bytes, info.dims, info.flipped, size);
  Volume volume;
  volume.dims = info.dims;
  volume.spacing = info.spacing;
  volume.type = info.type;
  switch (info.stored_type) {
    case StoredType::float32: decode_floats<float>(volume, info, bytes, range); break;
    case StoredType::float64: decode_floats<double>(volume, info, bytes, range); break;
    case StoredType::int32: decode_floats<std::int32_t>(volume, info, bytes, range); break;
    case StoredType::uint32: decode_floats<std::uint32_t>(volume, info, bytes, range); break;
    case StoredType::uint8: fill_integers<std::uint8_t>(info, bytes); volume.data = std::move(bytes); break;
    case StoredType::int8: fill_integers<std::int8_t>(info, bytes); volume.data = std::move(bytes); break;
    case StoredType::uint16: fill_integers<std::uint16_t>(info, bytes); volume.data = std::move(bytes); break;
    case StoredType::int16: fill_integers<std::int16_t>(info, bytes); volume.data = std::move(bytes); break;
    default: throw std::logic_error("decode_voxels: " + to_string(info.stored_type) + " has no in-memory type");
  }
  if (volume.type != VoxelType::float32) volume.integer_range = range;
  return volume;
}

}  // namespace strata
