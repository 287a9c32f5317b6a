#pragma once
// A coarse picture of where a volume can show anything, for partitioning a volume that no process
// holds whole (docs/cluster.md). A macro cell is cell_size^3 trilinear cells (brick_partition.hpp's
// cost model): its range is [min, max] of the normalized values of every voxel its samples
// interpolate, cell_size + 1 voxels per axis, so neighbouring macro cells share a voxel layer. A
// trilinear cell's range lies inside its macro cell's, which makes "empty" from the coarse grid a
// safe promise: BrickPartition::build(const CoarseCostGrid&, ...).
//
// From a file, each cluster rank scans a z-slab of macro-cell rows by offset (scan_coarse_rows), the
// ranks exchange their rows, and every rank assembles the same grid (assemble_coarse_grid).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "volume.hpp"
#include "volume_files/volume_file.hpp"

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

// Reads the voxels of rows [first_row, last_row) by offset (readable_by_offset must hold) and checks
// them as read_volume_file does: a NaN or Inf that is not the fill value, or a float64 beyond
// float32's range, is an InputError naming the file and the voxel. Adds to bytes_read.
CoarseRows scan_coarse_rows(const VolumeFileInfo& info, int cell_size, int first_row, int last_row,
                            std::uint64_t& bytes_read);

std::vector<std::byte> encode_coarse_rows(const CoarseRows& rows);
CoarseRows decode_coarse_rows(std::span<const std::byte> message);  // throws std::runtime_error if malformed

// The file's grid, normalized as read_volume_file would map the whole file, and for float data the
// value range that maps to [0, 1] (`range`, else the header's, else the data's own min and max).
struct FileCoarseGrid {
  CoarseCostGrid grid;
  glm::dvec2 value_range{0.0, 1.0};
};
// `shares` must cover every row once, in any order. Throws std::invalid_argument otherwise.
FileCoarseGrid assemble_coarse_grid(const VolumeFileInfo& info, std::optional<glm::dvec2> range, int cell_size,
                                    const std::vector<CoarseRows>& shares);

}  // namespace strata
