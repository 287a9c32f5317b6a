#pragma once
// A scalar volume on a regular grid, in host memory: what a reader or generator produces and what the
// GPU and the reference renderer sample. A volume owns its voxels, or borrows the application's
// (borrow_volume).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/errors.hpp"

namespace strata {

struct VolumeFileInfo;  // io/volume_file.hpp

// int8 is last so that the numbers of the older four stay what files and tables recorded.
enum class VoxelType { uint8, uint16, int16, float32, int8 };
inline constexpr std::array<VoxelType, 5> all_voxel_types = {VoxelType::uint8, VoxelType::int8, VoxelType::uint16,
                                                              VoxelType::int16, VoxelType::float32};

std::size_t voxel_size(VoxelType type);
std::string to_string(VoxelType type);

// The largest volume Strata accepts, in bytes of voxel data.
inline constexpr std::uint64_t max_volume_bytes = std::uint64_t(16) << 30;
// dims.x * dims.y * dims.z * voxel_size(type), computed without overflow (at most 2^50 for dims up
// to 65536); 0 if any dimension is below 1 or above 65536.
std::uint64_t volume_bytes(glm::ivec3 dims, VoxelType type);
// What is wrong with a volume of `dims` voxels of `type`, or empty: "dims 0x4x4 must each be in [1,
// 65536]", or "dims ... of uint16 need N bytes, more than the 16 GiB limit" (max_volume_bytes).
std::string dims_problem(glm::ivec3 dims, VoxelType type);

// The one rule for voxel values: finite and within float32's range. A NaN or Inf has no place on the
// transfer function's axis and would poison every ray through it, and a float64 beyond float32 has no
// place on the GPU, so Strata refuses such voxels where they come in (the file readers, the coarse
// scan, borrow_volume, a VolumeSequence's callback) rather than clamping them.
inline bool renderable_voxel(double value) { return std::abs(value) <= double(std::numeric_limits<float>::max()); }
// The error for voxel `position` whose value fails renderable_voxel, in one line: "WHERE: voxel (1,
// 2, 3) is NaN; Strata rejects non-finite voxels" (or +Inf, -Inf, or a number beyond float32).
InputError unrenderable_voxel(const std::string& where, glm::ivec3 position, double value);

// The one value map, from a voxel's raw value to the normalized v the transfer function takes:
// v = raw * scale + offset. Integer types map their full range to [0, 1] as the GPU's UNORM textures
// do (int8 and int16 through their sign-flipped R8 and R16_UNORM: (raw + 32768) / 65535), unless the
// scene gives a window: `integer_range`, the stored values that map to 0 and 1 (a scene's range in
// the file's units, taken back through its rescale: io/intensity.hpp). float32 maps value_range to
// [0, 1]. The reference, the macro cells, the emptiness tests and the partition's costs all map with
// it, so they agree with each other to the bit (and with the GPU's float mapping to its rounding).
struct ValueMap {
  double scale = 1.0, offset = 0.0;
  double operator()(double raw) const { return raw * scale + offset; }
};
ValueMap value_map(VoxelType type, glm::dvec2 value_range = {0.0, 1.0},
                   std::optional<glm::dvec2> integer_range = std::nullopt);
// The stored values of an integer type that its UNORM texture returns as 0 and 1: [0, 255] for
// uint8, [-128, 127] for int8 (sign-flipped), and so on. Throws std::invalid_argument for float32.
glm::dvec2 integer_type_range(VoxelType type);

// Voxel values sit at cell centres; the volume's box is dims * spacing world units centred at the
// origin. Integer data maps the type's full range to [0, 1] (as UNORM sampling does); float data maps
// value_range to [0, 1] (the identity, [0, 1], unless a scene gives "range").
struct Volume {
  glm::ivec3 dims{0};
  glm::dvec3 spacing{1.0};
  VoxelType type = VoxelType::uint8;
  glm::dvec2 value_range{0.0, 1.0};  // float32 only
  // Integer types only: the stored values that map to v = 0 and 1 (value_map); none: the type's range.
  std::optional<glm::dvec2> integer_range;
  // The voxels the volume owns (what readers and generators fill): x fastest, then y, then z; native
  // byte order; the held box only. Empty when the volume borrows: read voxels() instead.
  std::vector<std::byte> data;
  // Said while reading the file (a scene's spacing overriding the header's, an unevenly spaced axis):
  // apps/ prints them, engine/ does not.
  std::vector<std::string> warnings;
  // Where the voxels came from (format, file, byte offset, encoding); null for generated volumes.
  std::shared_ptr<const VolumeFileInfo> file_info;
  std::string file;  // the file the voxels came from, for messages (file_info's); empty when generated
  // The box of voxels `data` holds, [data_lo, data_lo + data_dims): an MPI rank reads only its bricks
  // and their ghosts (docs/cluster.md). data_dims 0 means the whole volume. dims, extent and box stay
  // the whole volume's, so world coordinates do not depend on what is held.
  glm::ivec3 data_lo{0};
  glm::ivec3 data_dims{0};
  // The application's voxels, laid out as `data` (borrow_volume); empty when the volume owns them.
  // Copying the volume copies this reference, not the voxels.
  std::span<const std::byte> borrowed;

  // The voxels, borrowed or owned: what every reader of voxels reads.
  std::span<const std::byte> voxels() const { return borrows() ? borrowed : std::span<const std::byte>(data); }
  bool borrows() const { return borrowed.data() != nullptr; }

  std::size_t voxel_count() const;
  glm::dvec3 extent() const { return glm::dvec3(dims) * spacing; }
  glm::dvec3 box_lo() const { return -0.5 * extent(); }
  glm::dvec3 box_hi() const { return 0.5 * extent(); }

  glm::ivec3 held_dims() const { return data_dims.x > 0 ? data_dims : dims; }
  // The position in `data` (in voxels) of voxel (x, y, z) of the whole volume, which must be held.
  std::size_t index(std::size_t x, std::size_t y, std::size_t z) const {
    const glm::ivec3 held = held_dims();
    return (x - std::size_t(data_lo.x)) +
           std::size_t(held.x) * ((y - std::size_t(data_lo.y)) + std::size_t(held.y) * (z - std::size_t(data_lo.z)));
  }
  ValueMap value_map() const { return strata::value_map(type, value_range, integer_range); }
  // The normalized value v of voxel (x, y, z), as the transfer function sees it.
  double normalized(std::size_t x, std::size_t y, std::size_t z) const;
  double normalized(std::size_t index) const;  // by position in voxels()
  // The affine map from the value a GPU texture returns (UNORM in [0, 1], or the raw float) to v,
  // (scale, offset). Throws InputError (naming the file, if any) when value_range is empty or its
  // scale or offset is beyond what a float holds: the GPU maps in float.
  glm::dvec2 texture_value_scale_offset() const;
};

// The volume's shape and value mapping without its voxels: what a renderer keeps of a time step it
// has uploaded, or a preflight of one it has not read.
Volume shape_of(const Volume& volume);

// A volume of the application's voxels, borrowed, not copied: dims.x * dims.y * dims.z voxels of
// `type` at `voxels`, laid out as Volume::data is, aligned to voxel_size(type). Float32 data maps
// value_range to [0, 1]; integer types map their full range (value_range stays [0, 1]).
//
// The memory must outlive the volume, every copy of it, and every renderer or VolumeSequence given
// one; and it must not change while any of them exists. Strata only reads it, from any of its threads
// (a renderer's upload threads, the reference renderer's workers), never writes it.
//
// Throws InputError, in one line starting "borrow_volume: ", for a null or misaligned pointer, dims
// out of range (dims_problem), a spacing that is not finite and positive, a float32 range that is not
// finite with lo < hi or that a float cannot map to [0, 1], a range other than [0, 1] for an integer
// type, or a float32 voxel that fails renderable_voxel (naming its position): float data is read once
// for that check.
Volume borrow_volume(const void* voxels, glm::ivec3 dims, VoxelType type, glm::dvec3 spacing,
                     glm::dvec2 value_range = {0.0, 1.0});

// Throws InputError ("WHERE: ...") if the shape of `volume` (dims, type, spacing, value range) is one
// borrow_volume refuses. Its voxels are not read.
void check_volume_shape(const Volume& volume, const std::string& where);
// Throws unrenderable_voxel(where, ...) for the first float32 voxel of `volume` that fails
// renderable_voxel; integer voxels always pass.
void check_voxel_values(const Volume& volume, const std::string& where);

}  // namespace strata
