#pragma once
// A file's coarse cost grid (partition/coarse_cost_grid.hpp), scanned by offset without holding the
// volume: each cluster rank scans a z-slab of macro-cell rows, the ranks exchange their rows
// (encode_coarse_rows), and every rank assembles the same grid.
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "strata/io/volume_file.hpp"
#include "strata/partition/coarse_cost_grid.hpp"

namespace strata {

// Reads the voxels of rows [first_row, last_row) by offset (readable_by_offset must hold) and checks
// them as read_volume_file does: a NaN or Inf that is not the fill value, or a float64 beyond
// float32's range, is an InputError naming the file and the voxel. Adds to bytes_read.
CoarseRows scan_coarse_rows(const VolumeFileInfo& info, int cell_size, int first_row, int last_row,
                            std::uint64_t& bytes_read);

// The file's grid, normalized as read_volume_file would map the whole file, and for float data the
// value range that maps to [0, 1] (`range`, else the header's, else the data's own min and max).
struct FileCoarseGrid {
  CoarseCostGrid grid;
  // What read_volume_box maps, in stored units: float data's range over the whole file, or an integer
  // type's window (none: its full range).
  std::optional<glm::dvec2> value_range;
};
// `shares` must cover every row once, in any order. Throws std::invalid_argument otherwise.
FileCoarseGrid assemble_coarse_grid(const VolumeFileInfo& info, std::optional<glm::dvec2> range, int cell_size,
                                    const std::vector<CoarseRows>& shares);

}  // namespace strata
