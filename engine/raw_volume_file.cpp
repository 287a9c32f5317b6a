#include "raw_volume_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include "scene.hpp"

namespace strata {

namespace {

std::string dims_text(glm::ivec3 d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

std::uint64_t checked_bytes(const std::string& name, glm::ivec3 dims, VoxelType type) {
  std::uint64_t bytes = volume_bytes(dims, type);
  if (bytes == 0) throw InputError(name + ": dims " + dims_text(dims) + " must each be in [1, 65536]");
  if (bytes > max_volume_bytes) {
    throw InputError(name + ": dims " + dims_text(dims) + " of " + to_string(type) + " need " +
                     std::to_string(bytes) + " bytes, more than the 16 GiB limit");
  }
  return bytes;
}

void check_range(const std::string& name, VoxelType type, const std::optional<glm::dvec2>& range) {
  if (!range) return;
  if (type != VoxelType::float32) {
    throw InputError(name + ": a value range applies only to float32 data, not " + to_string(type));
  }
  if (!std::isfinite(range->x) || !std::isfinite(range->y) || !(range->y > range->x)) {
    throw InputError(name + ": value range [" + std::to_string(range->x) + ", " + std::to_string(range->y) +
                     "] must be finite with hi > lo");
  }
}

std::vector<std::byte> read_exactly(const std::filesystem::path& file, const std::string& name,
                                    glm::ivec3 dims, VoxelType type, std::uint64_t bytes) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) throw InputError(name + ": cannot open volume file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open volume file");
  std::uint64_t size = std::filesystem::file_size(file, error);
  if (error) throw InputError(name + ": cannot read volume file: " + error.message());
  if (size != bytes) {
    throw InputError(name + ": size " + std::to_string(size) + " bytes, but dims " + dims_text(dims) + " of " +
                     to_string(type) + " need " + std::to_string(bytes) + " bytes");
  }
  std::vector<std::byte> data(bytes);
  in.read(reinterpret_cast<char*>(data.data()), std::streamsize(bytes));
  if (std::uint64_t(in.gcount()) != bytes) throw InputError(name + ": cannot read volume file");
  return data;
}

// The file is little-endian; Volume::data is in native order.
void to_native_order(std::vector<std::byte>& data, std::size_t size) {
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i + size <= data.size(); i += size) std::reverse(data.begin() + i, data.begin() + i + size);
  } else {
    (void)data;
    (void)size;
  }
}

// A NaN or Inf has no place on the transfer function's axis and would poison every ray through it,
// so such files are rejected rather than silently clamped.
void reject_non_finite(const std::string& name, const Volume& volume) {
  const std::size_t count = volume.voxel_count();
  for (std::size_t index = 0; index < count; ++index) {
    float value;
    std::memcpy(&value, volume.data.data() + index * sizeof(float), sizeof(float));
    if (std::isfinite(value)) continue;
    std::size_t nx = std::size_t(volume.dims.x), ny = std::size_t(volume.dims.y);
    std::string where = "(" + std::to_string(index % nx) + ", " + std::to_string(index / nx % ny) + ", " +
                        std::to_string(index / (nx * ny)) + ")";
    std::string what = std::isnan(value) ? "NaN" : (value > 0 ? "+Inf" : "-Inf");
    throw InputError(name + ": voxel " + where + " is " + what + "; Strata rejects non-finite voxels");
  }
}

}  // namespace

Volume read_raw_volume(const std::filesystem::path& file, glm::ivec3 dims, VoxelType type,
                       std::optional<glm::dvec2> range, glm::dvec3 spacing) {
  const std::string name = file.string();
  std::uint64_t bytes = checked_bytes(name, dims, type);
  check_range(name, type, range);
  Volume volume;
  volume.dims = dims;
  volume.spacing = spacing;
  volume.type = type;
  volume.value_range = range.value_or(glm::dvec2(0.0, 1.0));
  volume.data = read_exactly(file, name, dims, type, bytes);
  to_native_order(volume.data, voxel_size(type));
  if (type == VoxelType::float32) reject_non_finite(name, volume);
  return volume;
}

}  // namespace strata
