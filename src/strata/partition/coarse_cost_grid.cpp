#include "strata/partition/coarse_cost_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "strata/partition/value_ranges.hpp"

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


void put_int(std::vector<std::byte>& out, std::int64_t value) {
  const std::size_t at = out.size();
  out.resize(at + sizeof value);
  std::memcpy(out.data() + at, &value, sizeof value);
}

}  // namespace

CoarseRowAccumulator::CoarseRowAccumulator(glm::ivec3 dims, int cell_size, int first_row, int last_row)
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

int coarse_cells(int voxels, int cell_size) {
  const int cells = std::max(voxels - 1, 1);
  return (cells + cell_size - 1) / cell_size;
}

std::pair<int, int> coarse_cell_voxels(int cell, int voxels, int cell_size) {
  return {std::min(cell * cell_size, voxels - 1), std::min((cell + 1) * cell_size, voxels - 1)};
}

CoarseCostGrid coarse_cost_grid(const Volume& volume, int cell_size) {
  if (cell_size < 1) throw std::invalid_argument("coarse_cost_grid: cell_size must be >= 1");
  if (volume.held_dims() != volume.dims || volume.voxels().size() != volume_bytes(volume.dims, volume.type))
    throw std::invalid_argument("coarse_cost_grid: the volume must hold all its voxels");
  const glm::ivec3 d = volume.dims;
  CoarseCostGrid grid;
  grid.volume_dims = d;
  grid.cell_size = cell_size;
  grid.cells = {coarse_cells(d.x, cell_size), coarse_cells(d.y, cell_size), coarse_cells(d.z, cell_size)};
  std::array<std::vector<VoxelSpan>, 3> spans;
  for (int a = 0; a < 2; ++a)
    for (int c = 0; c < grid.cells[a]; ++c) {
      auto [first, last] = coarse_cell_voxels(c, d[a], cell_size);
      spans[std::size_t(a)].push_back({first, last});
    }
  // One row of macro cells at a time: the scan holds that row's slab of voxel rows, not the volume's.
  for (int row = 0; row < grid.cells.z; ++row) {
    auto [first, last] = coarse_cell_voxels(row, d.z, cell_size);
    spans[2] = {{first, last}};
    const BoxValueRanges cells = value_ranges(volume, spans);
    grid.lo.insert(grid.lo.end(), cells.lo.begin(), cells.lo.end());
    grid.hi.insert(grid.hi.end(), cells.hi.begin(), cells.hi.end());
  }
  return grid;
}

std::pair<int, int> coarse_rows_of(int rank, int ranks, int rows) {
  auto start = [&](int r) { return int(std::int64_t(rows) * r / ranks); };
  return {start(rank), start(rank + 1)};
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

}  // namespace strata
