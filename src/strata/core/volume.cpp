#include "strata/core/volume.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "strata/core/errors.hpp"

namespace strata {

namespace {

template <class T>
T load(const std::vector<std::byte>& data, std::size_t index) {
  // memcpy, not a cast: the byte vector gives no alignment guarantee for T.
  T value;
  std::memcpy(&value, data.data() + index * sizeof(T), sizeof(T));
  return value;
}

// The GPU maps a texel x to x * scale + offset in float: a number float cannot hold there (a range
// narrower than 3e-39 gives an infinite scale, and x * inf - inf is NaN in every sample; one wider
// than 8e37 a scale that flushes to 0) gives NaN or a constant image.
bool normal_float(double x) {
  return x == 0.0 || (std::abs(x) >= double(std::numeric_limits<float>::min()) &&
                      std::abs(x) <= double(std::numeric_limits<float>::max()));
}

std::string range_text(glm::dvec2 range) {
  char text[64];
  std::snprintf(text, sizeof text, "[%g, %g]", range.x, range.y);
  return text;
}

}  // namespace

std::size_t voxel_size(VoxelType type) {
  switch (type) {
    case VoxelType::uint8: return 1;
    case VoxelType::uint16: return 2;
    case VoxelType::int16: return 2;
    case VoxelType::float32: return 4;
  }
  throw std::invalid_argument("voxel_size: unknown VoxelType");
}

std::string to_string(VoxelType type) {
  switch (type) {
    case VoxelType::uint8: return "uint8";
    case VoxelType::uint16: return "uint16";
    case VoxelType::int16: return "int16";
    case VoxelType::float32: return "float32";
  }
  throw std::invalid_argument("to_string: unknown VoxelType");
}

std::uint64_t volume_bytes(glm::ivec3 dims, VoxelType type) {
  constexpr int max_dim = 65536;
  for (int i = 0; i < 3; ++i) {
    if (dims[i] < 1 || dims[i] > max_dim) return 0;
  }
  return std::uint64_t(dims.x) * std::uint64_t(dims.y) * std::uint64_t(dims.z) * voxel_size(type);
}

std::size_t Volume::voxel_count() const {
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0) return 0;
  return std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
}

double Volume::normalized(std::size_t x, std::size_t y, std::size_t z) const {
  return normalized(index(x, y, z));
}

ValueMap value_map(VoxelType type, glm::dvec2 value_range) {
  switch (type) {
    case VoxelType::uint8: return {1.0 / 255.0, 0.0};
    case VoxelType::uint16: return {1.0 / 65535.0, 0.0};
    // The GPU samples int16 as R16_UNORM after flipping the sign bit, i.e. (x + 32768) / 65535.
    case VoxelType::int16: return {1.0 / 65535.0, 32768.0 / 65535.0};
    case VoxelType::float32: {
      const double width = value_range.y - value_range.x;
      return {1.0 / width, -value_range.x / width};
    }
  }
  throw std::invalid_argument("value_map: unknown VoxelType");
}

double Volume::normalized(std::size_t index) const {
  const ValueMap map = value_map();
  switch (type) {
    case VoxelType::uint8: return map(load<std::uint8_t>(data, index));
    case VoxelType::uint16: return map(load<std::uint16_t>(data, index));
    case VoxelType::int16: return map(load<std::int16_t>(data, index));
    case VoxelType::float32: return map(load<float>(data, index));
  }
  throw std::invalid_argument("Volume::normalized: unknown VoxelType");
}

glm::dvec2 Volume::texture_value_scale_offset() const {
  if (type != VoxelType::float32) return {1.0, 0.0};  // UNORM textures return the mapped value
  const double width = value_range.y - value_range.x;
  const ValueMap value = value_map();
  glm::dvec2 map(value.scale, value.offset);
  if (!(width > 0.0) || !normal_float(map.x) || !normal_float(map.y)) {
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, "%g, offset %g", map.x, map.y + 0.0);  // + 0: no "-0"
    throw InputError((file.empty() ? std::string() : file + ": ") + "value range " +
                     range_text(value_range) + " cannot be mapped to [0, 1] in float (scale " + numbers +
                     "): give a range whose width and offset a float can hold");
  }
  return map;
}

}  // namespace strata
