#include "strata/io/coarse_rows_scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "strata/core/errors.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/io/region_reader.hpp"
#include "strata/io/voxel_decode.hpp"

namespace strata {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The stored values of a slab, checked and fill-handled as decode_voxels does, into the accumulator.
template <class T>
void scan_slab(const VolumeFileInfo& info, const std::vector<std::byte>& bytes, int z0, CoarseRowAccumulator& cells) {
  const glm::ivec3 d = info.dims;
  const std::optional<double>& fill = info.fill_value;
  // The decoder's fill rule (voxel_decode.hpp): integer fill voxels count as the type's lowest value.
  // 32-bit integers are read as float32 (voxel_decode.hpp), so they take the float rules.
  constexpr bool stays_integer = std::is_integral_v<T> && sizeof(T) < 4;
  std::optional<T> integer_fill_value;
  if constexpr (stays_integer) integer_fill_value = integer_fill<T>(fill);
  const std::size_t count = bytes.size() / sizeof(T);
  for (std::size_t n = 0; n < count; ++n) {
    const int x = int(n % std::size_t(d.x)), y = int(n / std::size_t(d.x) % std::size_t(d.y));
    const int z = z0 + int(n / (std::size_t(d.x) * std::size_t(d.y)));
    const T value = load_voxel<T>(bytes.data(), n);
    if constexpr (stays_integer) {
      const bool is_fill = integer_fill_value && value == *integer_fill_value;
      const double v = is_fill ? double(std::numeric_limits<T>::lowest()) : double(value);
      cells.at(x, y, z, [&](std::size_t c) { cells.widen(c, v, v); });
    } else {
      if (is_float_fill(value, fill)) {
        cells.at(x, y, z, [&](std::size_t c) { cells.rows().fill[c] = 1; });
        continue;
      }
      if (!renderable_voxel(double(value))) throw unrenderable_voxel(info.file.string(), {x, y, z}, double(value));
      if (std::is_integral_v<T> && std::abs(double(value)) > float32_exact_integers)
        throw inexact_integer_voxel(info.file.string(), {x, y, z}, double(value));
      // The GPU samples the float32 the volume holds, so the range is over those.
      const double v = double(float(value));
      cells.at(x, y, z, [&](std::size_t c) { cells.widen(c, v, v); });
    }
  }
}

}  // namespace

CoarseRows scan_coarse_rows(const VolumeFileInfo& info, int cell_size, int first_row, int last_row,
                            std::uint64_t& bytes_read) {
  const glm::ivec3 d = info.dims;
  CoarseRowAccumulator cells(d, cell_size, first_row, last_row);
  if (first_row >= last_row) return std::move(cells.rows());
  const int z0 = coarse_cell_voxels(first_row, d.z, cell_size).first;
  const int z1 = coarse_cell_voxels(last_row - 1, d.z, cell_size).second + 1;
  const std::vector<std::byte> bytes = read_box_bytes(info, {0, 0, z0}, {d.x, d.y, z1}, bytes_read);
  switch (info.stored_type) {
    case StoredType::uint8: scan_slab<std::uint8_t>(info, bytes, z0, cells); break;
    case StoredType::int8: scan_slab<std::int8_t>(info, bytes, z0, cells); break;
    case StoredType::int32: scan_slab<std::int32_t>(info, bytes, z0, cells); break;
    case StoredType::uint32: scan_slab<std::uint32_t>(info, bytes, z0, cells); break;
    case StoredType::uint16: scan_slab<std::uint16_t>(info, bytes, z0, cells); break;
    case StoredType::int16: scan_slab<std::int16_t>(info, bytes, z0, cells); break;
    case StoredType::float32: scan_slab<float>(info, bytes, z0, cells); break;
    case StoredType::float64: scan_slab<double>(info, bytes, z0, cells); break;
    default: throw std::logic_error("scan_coarse_rows: " + to_string(info.stored_type) + " has no in-memory type");
  }
  return std::move(cells.rows());
}

FileCoarseGrid assemble_coarse_grid(const VolumeFileInfo& info, std::optional<glm::dvec2> range, int cell_size,
                                    const std::vector<CoarseRows>& shares) {
  FileCoarseGrid out;
  CoarseCostGrid& grid = out.grid;
  grid.volume_dims = info.dims;
  grid.cell_size = cell_size;
  grid.cells = {coarse_cells(info.dims.x, cell_size), coarse_cells(info.dims.y, cell_size),
                coarse_cells(info.dims.z, cell_size)};
  const std::size_t per_row = std::size_t(grid.cells.x) * std::size_t(grid.cells.y);
  const std::size_t count = per_row * std::size_t(grid.cells.z);
  std::vector<double> lo(count), hi(count);
  std::vector<std::uint8_t> fill(count), seen(std::size_t(grid.cells.z), 0);
  for (const CoarseRows& share : shares) {
    if (share.first_row < 0 || share.last_row > grid.cells.z || share.first_row > share.last_row ||
        share.lo.size() != per_row * std::size_t(share.last_row - share.first_row))
      throw std::invalid_argument("assemble_coarse_grid: a share does not fit the grid");
    for (int r = share.first_row; r < share.last_row; ++r) {
      if (seen[std::size_t(r)]++) throw std::invalid_argument("assemble_coarse_grid: row given twice");
    }
    const std::size_t at = per_row * std::size_t(share.first_row);
    std::copy(share.lo.begin(), share.lo.end(), lo.begin() + std::ptrdiff_t(at));
    std::copy(share.hi.begin(), share.hi.end(), hi.begin() + std::ptrdiff_t(at));
    std::copy(share.fill.begin(), share.fill.end(), fill.begin() + std::ptrdiff_t(at));
  }
  if (std::count(seen.begin(), seen.end(), 0) > 0) throw std::invalid_argument("assemble_coarse_grid: rows missing");
  grid.lo.resize(count);
  grid.hi.resize(count);
  range = stored_range(info, range);  // the scene's range is in the file's rescaled units
  if (info.type != VoxelType::float32) {
    out.value_range = range;
    const ValueMap map = value_map(info.type, {0.0, 1.0}, range);  // as Volume::normalized maps the voxels once read
    for (std::size_t c = 0; c < count; ++c) {
      grid.lo[c] = map(lo[c]);
      grid.hi[c] = map(hi[c]);
    }
    return out;
  }
  // The whole file's range, as decode_voxels finds it over every non-fill voxel.
  double data_lo = inf, data_hi = -inf;
  for (std::size_t c = 0; c < count; ++c)
    if (lo[c] <= hi[c]) data_lo = std::min(data_lo, lo[c]), data_hi = std::max(data_hi, hi[c]);
  const glm::dvec2 value_range = float_value_range(info, data_lo, data_hi, range);
  out.value_range = value_range;
  const double base = value_range.x, width = value_range.y - value_range.x;
  const ValueMap map = value_map(VoxelType::float32, value_range);
  const double fill_v = map(double(float(base - width)));  // decode_voxels' empty value
  for (std::size_t c = 0; c < count; ++c) {
    grid.lo[c] = lo[c] <= hi[c] ? map(lo[c]) : inf;
    grid.hi[c] = lo[c] <= hi[c] ? map(hi[c]) : -inf;
    if (fill[c]) grid.lo[c] = std::min(grid.lo[c], fill_v), grid.hi[c] = std::max(grid.hi[c], fill_v);
  }
  return out;
}

}  // namespace strata
