#include "raw_volume_file.hpp"

#include <cmath>
#include <string>

#include "number_text.hpp"
#include "scene.hpp"
#include "volume_files/volume_file.hpp"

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
    throw InputError(name + ": value range [" + number_text(range->x) + ", " + number_text(range->y) +
                     "] must be finite with hi > lo");
  }
}

}  // namespace

Volume read_raw_volume(const std::filesystem::path& file, glm::ivec3 dims, VoxelType type,
                       std::optional<glm::dvec2> range, glm::dvec3 spacing) {
  const std::string name = file.string();
  checked_bytes(name, dims, type);
  check_range(name, type, range);
  // The same reading as every other format (volume_files/): size check, byte order, NaN and Inf.
  Volume volume = read_volume_file(raw_file_info(file, dims, type), range);
  volume.spacing = spacing;
  return volume;
}

}  // namespace strata
