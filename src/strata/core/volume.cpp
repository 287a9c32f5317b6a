#include "strata/core/volume.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "strata/core/errors.hpp"
#include "strata/core/number_text.hpp"

namespace strata {

namespace {

template <class T>
T load(std::span<const std::byte> data, std::size_t index) {
  // memcpy, not a cast: a span of bytes gives no alignment guarantee for T.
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
    case VoxelType::uint8:
    case VoxelType::int8: return 1;
    case VoxelType::uint16: return 2;
    case VoxelType::int16: return 2;
    case VoxelType::float32: return 4;
  }
  throw std::invalid_argument("voxel_size: unknown VoxelType");
}

std::string to_string(VoxelType type) {
  switch (type) {
    case VoxelType::uint8: return "uint8";
    case VoxelType::int8: return "int8";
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

std::string dims_problem(glm::ivec3 dims, VoxelType type) {
  const std::string text =
      "dims " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z);
  const std::uint64_t bytes = volume_bytes(dims, type);
  if (bytes == 0) return text + " must each be in [1, 65536]";
  if (bytes > max_volume_bytes)
    return text + " of " + to_string(type) + " need " + std::to_string(bytes) + " bytes, more than the 16 GiB limit";
  return {};
}

InputError unrenderable_voxel(const std::string& where, glm::ivec3 position, double value) {
  const std::string voxel = where + ": voxel (" + std::to_string(position.x) + ", " + std::to_string(position.y) +
                            ", " + std::to_string(position.z) + ") is ";
  if (std::isnan(value)) return InputError(voxel + "NaN; Strata rejects non-finite voxels");
  if (std::isinf(value))
    return InputError(voxel + (value > 0 ? "+Inf" : "-Inf") + "; Strata rejects non-finite voxels");
  return InputError(voxel + number_text(value) + ", beyond the float32 range Strata renders");
}

std::size_t Volume::voxel_count() const {
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0) return 0;
  return std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z);
}

double Volume::normalized(std::size_t x, std::size_t y, std::size_t z) const {
  return normalized(index(x, y, z));
}

glm::dvec2 integer_type_range(VoxelType type) {
  switch (type) {
    case VoxelType::uint8: return {0.0, 255.0};
    case VoxelType::int8: return {-128.0, 127.0};
    case VoxelType::uint16: return {0.0, 65535.0};
    case VoxelType::int16: return {-32768.0, 32767.0};
    case VoxelType::float32: break;
  }
  throw std::invalid_argument("integer_type_range: " + to_string(type) + " is not an integer type");
}

ValueMap value_map(VoxelType type, glm::dvec2 value_range, std::optional<glm::dvec2> integer_range) {
  // Integer types without a window: the GPU samples uint8 and uint16 as UNORM, int8 and int16 as
  // UNORM after flipping the sign bit, i.e. (x + 128) / 255 and (x + 32768) / 65535. Written as
  // these quotients rather than through the general window, so the numbers stay the ones every
  // earlier image was rendered with.
  if (type != VoxelType::float32 && !integer_range) {
    switch (type) {
      case VoxelType::uint8: return {1.0 / 255.0, 0.0};
      case VoxelType::int8: return {1.0 / 255.0, 128.0 / 255.0};
      case VoxelType::uint16: return {1.0 / 65535.0, 0.0};
      case VoxelType::int16: return {1.0 / 65535.0, 32768.0 / 65535.0};
      case VoxelType::float32: break;
    }
  }
  const glm::dvec2 range = type == VoxelType::float32 ? value_range : *integer_range;
  const double width = range.y - range.x;
  return {1.0 / width, -range.x / width};
}

double Volume::normalized(std::size_t index) const {
  const ValueMap map = value_map();
  switch (type) {
    case VoxelType::uint8: return map(load<std::uint8_t>(voxels(), index));
    case VoxelType::int8: return map(load<std::int8_t>(voxels(), index));
    case VoxelType::uint16: return map(load<std::uint16_t>(voxels(), index));
    case VoxelType::int16: return map(load<std::int16_t>(voxels(), index));
    case VoxelType::float32: return map(load<float>(voxels(), index));
  }
  throw std::invalid_argument("Volume::normalized: unknown VoxelType");
}

glm::dvec2 Volume::texture_value_scale_offset() const {
  if (type != VoxelType::float32 && !integer_range) return {1.0, 0.0};  // UNORM textures return the mapped value
  const glm::dvec2 range = type == VoxelType::float32 ? value_range : *integer_range;
  const double width = range.y - range.x;
  const ValueMap value = value_map();
  glm::dvec2 map(value.scale, value.offset);
  if (type != VoxelType::float32) {
    // The texture returns u = (x - t.x) / (t.y - t.x) for the type's range t; x * scale + offset
    // is then u * (t.y - t.x) * scale + (t.x * scale + offset).
    const glm::dvec2 t = integer_type_range(type);
    map = {(t.y - t.x) * value.scale, value(t.x)};
  }
  if (!(width > 0.0) || !normal_float(map.x) || !normal_float(map.y)) {
    char numbers[96];
    std::snprintf(numbers, sizeof numbers, "%g, offset %g", map.x, map.y + 0.0);  // + 0: no "-0"
    throw InputError((file.empty() ? std::string() : file + ": ") + "value range " +
                     range_text(range) + " cannot be mapped to [0, 1] in float (scale " + numbers +
                     "): give a range whose width and offset a float can hold");
  }
  return map;
}

Volume shape_of(const Volume& volume) {
  Volume shape;
  shape.dims = volume.dims;
  shape.spacing = volume.spacing;
  shape.type = volume.type;
  shape.value_range = volume.value_range;
  shape.integer_range = volume.integer_range;
  return shape;
}

void check_volume_shape(const Volume& volume, const std::string& where) {
  if (std::string problem = dims_problem(volume.dims, volume.type); !problem.empty())
    throw InputError(where + ": " + problem);
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(volume.spacing[a]) || !(volume.spacing[a] > 0.0))
      throw InputError(where + ": spacing " + vector_text(volume.spacing) + ": each must be a finite number > 0");
  if (volume.type != VoxelType::float32 && volume.value_range != glm::dvec2(0.0, 1.0))
    throw InputError(where + ": value range " + range_text(volume.value_range) + " given for " +
                     to_string(volume.type) +
                     " voxels: only float32 takes a range (integer types take a window, integer_range)");
  if (volume.type == VoxelType::float32 && volume.integer_range)
    throw InputError(where + ": a window (integer_range) given for float32 voxels, which take a value range");
  if (volume.type != VoxelType::float32 && !volume.integer_range) return;
  const glm::dvec2 range = volume.integer_range.value_or(volume.value_range);
  // texture_value_scale_offset lets an infinite bound through whose scale rounds to 0.
  if (!std::isfinite(range.x) || !std::isfinite(range.y) || !(range.y > range.x))
    throw InputError(where + ": value range " + range_text(range) + " needs finite lo < hi");
  Volume named = shape_of(volume);  // the shape alone, so that the message names `where`
  named.file = where;
  named.texture_value_scale_offset();
}

void check_voxel_values(const Volume& volume, const std::string& where) {
  if (volume.type != VoxelType::float32) return;
  const std::span<const std::byte> voxels = volume.voxels();
  const std::size_t count = voxels.size() / sizeof(float);
  for (std::size_t i = 0; i < count; ++i) {
    const float value = load<float>(voxels, i);
    if (renderable_voxel(double(value))) continue;
    const glm::ivec3 held = volume.held_dims();
    const glm::ivec3 at(int(i % std::size_t(held.x)), int(i / std::size_t(held.x) % std::size_t(held.y)),
                        int(i / (std::size_t(held.x) * std::size_t(held.y))));
    throw unrenderable_voxel(where, volume.data_lo + at, double(value));
  }
}

Volume borrow_volume(const void* voxels, glm::ivec3 dims, VoxelType type, glm::dvec3 spacing, glm::dvec2 value_range) {
  const std::string where = "borrow_volume";
  if (voxels == nullptr) throw InputError(where + ": the voxel pointer is null");
  // The reference renderer reads voxels as T, which needs T's alignment.
  if (reinterpret_cast<std::uintptr_t>(voxels) % voxel_size(type) != 0)
    throw InputError(where + ": the voxel pointer is not aligned to " + std::to_string(voxel_size(type)) +
                     " bytes, as " + to_string(type) + " voxels need");
  Volume volume;
  volume.dims = dims;
  volume.spacing = spacing;
  volume.type = type;
  volume.value_range = value_range;
  check_volume_shape(volume, where);
  volume.borrowed = {static_cast<const std::byte*>(voxels), std::size_t(volume_bytes(dims, type))};
  check_voxel_values(volume, where);
  return volume;
}

}  // namespace strata
