#include "strata/io/region_reader.hpp"

#include <bit>
#include <fstream>
#include <memory>

#include "strata/core/host_memory.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/voxel_decode.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

ByteOrder native_order() { return std::endian::native == std::endian::big ? ByteOrder::big : ByteOrder::little; }

void read_at(std::ifstream& in, const VolumeFileInfo& info, std::uint64_t offset, std::byte* out, std::size_t n) {
  in.seekg(std::streamoff(offset));
  in.read(reinterpret_cast<char*>(out), std::streamsize(n));
  if (!in || std::size_t(in.gcount()) != n) throw InputError(data_file_phrase(info) + ": cannot read volume file");
}

}  // namespace

bool readable_by_offset(const VolumeFileInfo& info) { return info.data.encoding == Encoding::raw; }

std::vector<std::byte> read_box_bytes(const VolumeFileInfo& info, glm::ivec3 lo, glm::ivec3 hi,
                                      std::uint64_t& bytes_read) {
  const glm::ivec3 n = info.dims, box = hi - lo;
  if (glm::any(glm::lessThan(lo, glm::ivec3(0))) || glm::any(glm::greaterThan(hi, n)) ||
      glm::any(glm::lessThanEqual(box, glm::ivec3(0))))
    throw std::invalid_argument("read_box_bytes: the box is not inside the volume");
  std::ifstream in = open_raw_data(info);
  const std::size_t size = stored_size(info.stored_type);
  // A flipped axis stores voxel k at file index n - 1 - k: the box is read where it sits in the file
  // and flipped afterwards, like the whole volume.
  glm::ivec3 file_lo = lo;
  for (int a = 0; a < 3; ++a)
    if (info.flipped[a]) file_lo[a] = n[a] - hi[a];
  auto offset_of = [&](int x, int y, int z) {
    return info.data.file_offset() + ((std::uint64_t(z) * std::uint64_t(n.y) + std::uint64_t(y)) * std::uint64_t(n.x) +
                                      std::uint64_t(x)) * size;
  };
  const std::size_t row = std::size_t(box.x) * size;
  std::vector<std::byte> bytes(row * std::size_t(box.y) * std::size_t(box.z));
  std::byte* dst = bytes.data();
  for (int z = file_lo.z; z < file_lo.z + box.z; ++z) {
    if (box.x == n.x) {  // whole rows: the slice's part is one run of the file
      read_at(in, info, offset_of(0, file_lo.y, z), dst, row * std::size_t(box.y));
      dst += row * std::size_t(box.y);
      continue;
    }
    for (int y = file_lo.y; y < file_lo.y + box.y; ++y, dst += row) read_at(in, info, offset_of(file_lo.x, y, z), dst, row);
  }
  bytes_read += bytes.size();
  to_native_order(bytes, size, info.data.byte_order);
  if (glm::any(info.flipped)) flip_axes(bytes, box, info.flipped, size);
  return bytes;
}

Volume read_volume_box(const VolumeFileInfo& info, glm::ivec3 lo, glm::ivec3 hi, std::optional<glm::dvec2> value_range,
                       std::uint64_t& bytes_read) {
  VolumeFileInfo box = info;  // the box as decode_voxels sees it: already in native order and unflipped
  box.dims = hi - lo;
  require_host_memory(decode_peak_bytes(info, box.dims), info.file.string(),
                      "a box of " + shape_text(box.dims, info.stored_type));
  box.flipped = glm::bvec3(false);
  box.data.byte_order = native_order();
  Volume volume = decode_voxels(box, read_box_bytes(info, lo, hi, bytes_read), value_range);
  volume.dims = info.dims;
  volume.data_lo = lo;
  volume.data_dims = hi - lo;
  volume.warnings = info.warnings;
  volume.file_info = std::make_shared<const VolumeFileInfo>(info);
  volume.file = info.file.string();
  return volume;
}

}  // namespace strata
