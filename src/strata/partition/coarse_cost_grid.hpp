#pragma once
// A coarse picture of where a volume can show anything, for partitioning a volume that no process
// holds whole (docs/cluster.md). A macro cell is cell_size^3 trilinear cells (brick_partition.hpp's
// cost model): its range is [min, max] of the normalized values of every voxel its samples
// interpolate, cell_size + 1 voxels per axis, so neighbouring macro cells share a voxel layer. A
// trilinear cell's range lies inside its macro cell's, which makes "empty" from the coarse grid a
// safe promise: BrickPartition::build(const CoarseCostGrid&, ...).
//
// From a file, each cluster rank scans a z-slab of macro-cell rows by offset (io/coarse_rows_scan.hpp),
// the ranks exchange their rows, and every rank assembles the same grid.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/volume.hpp"
#include <array>

namespace strata {

inline constexpr int kCoarseCellSize = 8;

struct CoarseCostGrid {
  glm::ivec3 volume_dims{0};
  int cell_size = kCoarseCellSize;
  glm::ivec3 cells{0};
  std::vector<double> lo, hi;  // per macro cell, x fastest; may be -inf / +inf

  std::size_t index(int x, int y, int z) const {
    return (std::size_t(z) * std::size_t(cells.y) + std::size_t(y)) * std::size_t(cells.x) + std::size_t(x);
  }
};

// Macro cells along an axis of n voxels: the max(n - 1, 1) trilinear cells in groups of cell_size.
int coarse_cells(int voxels, int cell_size);
// The voxels [first, last] (inclusive) whose values samples in macro cell c interpolate.
std::pair<int, int> coarse_cell_voxels(int cell, int voxels, int cell_size);

// From a volume in memory (the whole of it); a value that is not finite widens its cells to
// everything, as the voxel-level build treats it. Throws std::invalid_argument for cell_size < 1 or a
// volume that holds only a box.
CoarseCostGrid coarse_cost_grid(const Volume& volume, int cell_size = kCoarseCellSize);

// One rank's share of a file's grid: macro-cell rows (along z) [first_row, last_row), in stored values.
struct CoarseRows {
  int first_row = 0, last_row = 0;
  std::vector<double> lo, hi;      // over the cells' non-fill voxels; lo > hi if all are fill
  std::vector<std::uint8_t> fill;  // float data: a fill voxel is among them
};

// The rows of `rank` among `ranks`: contiguous z-slabs of about equal size (some empty if ranks > rows).
std::pair<int, int> coarse_rows_of(int rank, int ranks, int rows);

// Macro-cell ranges over the z-range of cell rows [first_row, last_row), filled voxel by voxel from a
// file read by offset (io/coarse_rows_scan.hpp), whose fill voxels and checks the scan of a volume in
// memory (coarse_cost_grid, with value_ranges.hpp) has no use for; the two give the same ranges.
class CoarseRowAccumulator {
 public:
  CoarseRowAccumulator(glm::ivec3 dims, int cell_size, int first_row, int last_row);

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

std::vector<std::byte> encode_coarse_rows(const CoarseRows& rows);
CoarseRows decode_coarse_rows(std::span<const std::byte> message);  // throws std::runtime_error if malformed

}  // namespace strata
