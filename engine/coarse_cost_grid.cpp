#include "coarse_cost_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "scene.hpp"
#include "volume_files/reader_support.hpp"
#include "volume_files/region_reader.hpp"
#include "volume_files/voxel_decode.hpp"

namespace strata {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Per voxel along one axis: the one or two macro cells whose samples interpolate it (a voxel on a
// macro-cell boundary belongs to both sides).
std::vector<std::array<int, 2>> axis_cells(int voxels, int cell_size) {
  const int cells = coarse_cells(voxels, cell_size);
  std::vector<std::array<int, 2>> of;
  of.resize(std::size_t(voxels));
  for (int i = 0; i < voxels; ++i) {
    const int upper = std::min(i / cell_size, cells - 1);
    const int lower = i > 0 && i % cell_size == 0 ? std::min(i / cell_size - 1, cells - 1) : upper;
    of[std::size_t(i)] = {lower, upper};
  }
  return of;
}

// Macro-cell ranges over a z-range of cell rows, filled voxel by voxel.
class RangeAccumulator {
 public:
  RangeAccumulator(glm::ivec3 dims, int cell_size, int first_row, int last_row)
      : x_(axis_cells(dims.x, cell_size)), y_(axis_cells(dims.y, cell_size)), z_(axis_cells(dims.z, cell_size)),
        cells_(coarse_cells(dims.x, cell_size), coarse_cells(dims.y, cell_size), last_row - first_row),
        first_row_(first_row) {
    const std::size_t count = std::size_t(cells_.x) * std::size_t(cells_.y) * std::size_t(cells_.z);
    rows_.first_row = first_row;
    rows_.last_row = last_row;
    rows_.lo.assign(count, inf);
    rows_.hi.assign(count, -inf);
    rows_.fill.assign(count, 0);
  }

  // Voxel (x, y, z) of the volume holds `value` (lo and hi differ for a value that is not finite).
  template <class Update>
  void at(int x, int y, int z, Update&& update) {
    const auto& cz = z_[std::size_t(z)];
    const auto& cy = y_[std::size_t(y)];
    const auto& cx = x_[std::size_t(x)];
    for (int k = 0; k < (cz[0] == cz[1] ? 1 : 2); ++k) {
      const int row = cz[std::size_t(k)] - first_row_;
      if (row < 0 || row >= cells_.z) continue;  // the slab's shared boundary voxel, outside its rows
      for (int j = 0; j < (cy[0] == cy[1] ? 1 : 2); ++j)
        for (int i = 0; i < (cx[0] == cx[1] ? 1 : 2); ++i)
          update((std::size_t(row) * std::size_t(cells_.y) + std::size_t(cy[std::size_t(j)])) * std::size_t(cells_.x) +
                 std::size_t(cx[std::size_t(i)]));
    }
  }
  void widen(std::size_t cell, double lo, double hi) {
    rows_.lo[cell] = std::min(rows_.lo[cell], lo);
    rows_.hi[cell] = std::max(rows_.hi[cell], hi);
  }
  CoarseRows& rows() { return rows_; }

 private:
  std::vector<std::array<int, 2>> x_, y_, z_;
  glm::ivec3 cells_;
  int first_row_;
  CoarseRows rows_;
};

template <class T>
T load(const std::byte* data, std::size_t index) {
  T value;
  std::memcpy(&value, data + index * sizeof(T), sizeof(T));
  return value;
}

std::string position_text(int x, int y, int z) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ")";
}

// The stored values of a slab, checked and fill-handled as decode_voxels does, into the accumulator.
template <class T>
void scan_slab(const VolumeFileInfo& info, const std::vector<std::byte>& bytes, int z0, RangeAccumulator& cells) {
  const glm::ivec3 d = info.dims;
  const std::optional<double>& fill = info.fill_value;
  // Integer fill voxels become the type's lowest value (v = 0), only for a fill the type can hold.
  const bool integer_fill = std::is_integral_v<T> && fill && *fill == std::floor(*fill) &&
                            *fill >= double(std::numeric_limits<T>::lowest()) &&
                            *fill <= double(std::numeric_limits<T>::max());
  const std::size_t count = bytes.size() / sizeof(T);
  for (std::size_t n = 0; n < count; ++n) {
    const int x = int(n % std::size_t(d.x)), y = int(n / std::size_t(d.x) % std::size_t(d.y));
    const int z = z0 + int(n / (std::size_t(d.x) * std::size_t(d.y)));
    const T value = load<T>(bytes.data(), n);
    if constexpr (std::is_integral_v<T>) {
      const double v = integer_fill && value == T(*fill) ? double(std::numeric_limits<T>::lowest()) : double(value);
      cells.at(x, y, z, [&](std::size_t c) { cells.widen(c, v, v); });
    } else {
      if (fill && (std::isnan(*fill) ? std::isnan(value) : value == T(*fill))) {
        cells.at(x, y, z, [&](std::size_t c) { cells.rows().fill[c] = 1; });
        continue;
      }
      if (!std::isfinite(value))
        throw InputError(info.file.string() + ": voxel " + position_text(x, y, z) + " is " +
                         (std::isnan(value) ? "NaN" : (value > 0 ? "+Inf" : "-Inf")) +
                         "; Strata rejects non-finite voxels");
      if (std::abs(double(value)) > double(std::numeric_limits<float>::max()))
        throw InputError(info.file.string() + ": voxel " + position_text(x, y, z) + " is " +
                         number_text(double(value)) + ", beyond the float32 range Strata renders");
      // The GPU samples the float32 the volume holds, so the range is over those.
      const double v = double(float(value));
      cells.at(x, y, z, [&](std::size_t c) { cells.widen(c, v, v); });
    }
  }
}

void put_int(std::vector<std::byte>& out, std::int64_t value) {
  const std::size_t at = out.size();
  out.resize(at + sizeof value);
  std::memcpy(out.data() + at, &value, sizeof value);
}

}  // namespace

int coarse_cells(int voxels, int cell_size) {
  const int cells = std::max(voxels - 1, 1);
  return (cells + cell_size - 1) / cell_size;
}

std::pair<int, int> coarse_cell_voxels(int cell, int voxels, int cell_size) {
  return {std::min(cell * cell_size, voxels - 1), std::min((cell + 1) * cell_size, voxels - 1)};
}

CoarseCostGrid coarse_cost_grid(const Volume& volume, int cell_size) {
  if (cell_size < 1) throw std::invalid_argument("coarse_cost_grid: cell_size must be >= 1");
  if (volume.held_dims() != volume.dims || volume.data.size() != volume_bytes(volume.dims, volume.type))
    throw std::invalid_argument("coarse_cost_grid: the volume must hold all its voxels");
  const glm::ivec3 d = volume.dims;
  RangeAccumulator cells(d, cell_size, 0, coarse_cells(d.z, cell_size));
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x) {
        const double v = volume.normalized(std::size_t(x), std::size_t(y), std::size_t(z));
        const double lo = std::isfinite(v) ? v : -inf, hi = std::isfinite(v) ? v : inf;
        cells.at(x, y, z, [&](std::size_t c) { cells.widen(c, lo, hi); });
      }
  CoarseCostGrid grid;
  grid.volume_dims = d;
  grid.cell_size = cell_size;
  grid.cells = {coarse_cells(d.x, cell_size), coarse_cells(d.y, cell_size), coarse_cells(d.z, cell_size)};
  grid.lo = std::move(cells.rows().lo);
  grid.hi = std::move(cells.rows().hi);
  return grid;
}

std::pair<int, int> coarse_rows_of(int rank, int ranks, int rows) {
  auto start = [&](int r) { return int(std::int64_t(rows) * r / ranks); };
  return {start(rank), start(rank + 1)};
}

CoarseRows scan_coarse_rows(const VolumeFileInfo& info, int cell_size, int first_row, int last_row,
                            std::uint64_t& bytes_read) {
  const glm::ivec3 d = info.dims;
  RangeAccumulator cells(d, cell_size, first_row, last_row);
  if (first_row >= last_row) return std::move(cells.rows());
  const int z0 = coarse_cell_voxels(first_row, d.z, cell_size).first;
  const int z1 = coarse_cell_voxels(last_row - 1, d.z, cell_size).second + 1;
  const std::vector<std::byte> bytes = read_box_bytes(info, {0, 0, z0}, {d.x, d.y, z1}, bytes_read);
  switch (info.stored_type) {
    case StoredType::uint8: scan_slab<std::uint8_t>(info, bytes, z0, cells); break;
    case StoredType::uint16: scan_slab<std::uint16_t>(info, bytes, z0, cells); break;
    case StoredType::int16: scan_slab<std::int16_t>(info, bytes, z0, cells); break;
    case StoredType::float32: scan_slab<float>(info, bytes, z0, cells); break;
    case StoredType::float64: scan_slab<double>(info, bytes, z0, cells); break;
    default: throw std::logic_error("scan_coarse_rows: " + to_string(info.stored_type) + " has no in-memory type");
  }
  return std::move(cells.rows());
}

std::vector<std::byte> encode_coarse_rows(const CoarseRows& rows) {
  std::vector<std::byte> out;
  put_int(out, rows.first_row);
  put_int(out, rows.last_row);
  put_int(out, std::int64_t(rows.lo.size()));
  const std::size_t n = rows.lo.size(), at = out.size();
  out.resize(at + n * (2 * sizeof(double) + 1));
  if (n == 0) return out;  // a rank with no rows: memcpy from an empty vector's null data is undefined
  std::memcpy(out.data() + at, rows.lo.data(), n * sizeof(double));
  std::memcpy(out.data() + at + n * sizeof(double), rows.hi.data(), n * sizeof(double));
  std::memcpy(out.data() + at + 2 * n * sizeof(double), rows.fill.data(), n);
  return out;
}

CoarseRows decode_coarse_rows(std::span<const std::byte> message) {
  std::int64_t head[3];
  if (message.size() < sizeof head) throw std::runtime_error("coarse rows: a malformed message");
  std::memcpy(head, message.data(), sizeof head);
  const std::size_t n = std::size_t(head[2]);
  if (head[2] < 0 || message.size() != sizeof head + n * (2 * sizeof(double) + 1))
    throw std::runtime_error("coarse rows: a malformed message");
  CoarseRows rows{int(head[0]), int(head[1]), std::vector<double>(n), std::vector<double>(n), std::vector<std::uint8_t>(n)};
  if (n == 0) return rows;
  const std::byte* at = message.data() + sizeof head;
  std::memcpy(rows.lo.data(), at, n * sizeof(double));
  std::memcpy(rows.hi.data(), at + n * sizeof(double), n * sizeof(double));
  std::memcpy(rows.fill.data(), at + 2 * n * sizeof(double), n);
  return rows;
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
  if (info.type != VoxelType::float32) {
    const ValueMap map = value_map(info.type);  // as Volume::normalized maps the voxels once read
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
  out.value_range = float_value_range(info, data_lo, data_hi, range);
  const double base = out.value_range.x, width = out.value_range.y - out.value_range.x;
  const ValueMap map = value_map(VoxelType::float32, out.value_range);
  const double fill_v = map(double(float(base - width)));  // decode_voxels' empty value
  for (std::size_t c = 0; c < count; ++c) {
    grid.lo[c] = lo[c] <= hi[c] ? map(lo[c]) : inf;
    grid.hi[c] = lo[c] <= hi[c] ? map(hi[c]) : -inf;
    if (fill[c]) grid.lo[c] = std::min(grid.lo[c], fill_v), grid.hi[c] = std::max(grid.hi[c], fill_v);
  }
  return out;
}

}  // namespace strata
