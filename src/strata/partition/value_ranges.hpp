#pragma once
// The one scan for the least and greatest normalized value over boxes of a volume's voxels, which
// every emptiness test makes before it asks the one emptiness rule (transparency.hpp): the partition's
// trilinear cells (brick_partition), the coarse grid's macro cells (coarse_cost_grid), the ray
// caster's macro cells (macro_cells) and each time step's bricks (brick_emptiness).
//
// The boxes form a grid: along each axis a list of voxel spans (which may overlap), and box (i, j, k)
// is span i along x by span j along y by span k along z. The scan is separable (along x within each
// row, then along y, then along z) and runs on the stored values; only each box's two extremes are
// mapped to normalized values. The value map is increasing, so those are the least and greatest of
// the voxels' normalized values, to the bit.
//
// Memory: the x pass's result, (spans along x) x (rows the y and z spans cover) pairs of stored
// values, and less for the later passes; a caller with many rows scans them in slabs. Thread-safe.
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/volume.hpp"

namespace strata {

struct VoxelSpan {
  int first = 0, last = 0;  // voxels [first, last] along one axis, indices of the whole volume
};

struct BoxValueRanges {
  glm::ivec3 boxes{0};  // spans per axis
  // Per box, x fastest: the least and greatest normalized value of its voxels; -inf and +inf where a
  // voxel is not finite, so that no test calls its box empty by its range.
  std::vector<double> lo, hi;
  // Per box: every voxel is stored as texel 0 (raw 0; int16 -32768, uploaded with its sign bit
  // flipped). Filtering texels 0 gives exactly 0 on the GPU, so such a box can be judged on the one
  // value it shows (macro_cells); only the stored values can tell, not the normalized ones.
  std::vector<std::uint8_t> zero;
};

// The ranges of the boxes `spans` of `volume`, which must hold every voxel they cover (a volume that
// holds a box: Volume::data_lo). Throws std::invalid_argument for an axis without spans or a span
// that is empty or outside the held voxels.
BoxValueRanges value_ranges(const Volume& volume, const std::array<std::vector<VoxelSpan>, 3>& spans);

// The range of one box of voxels, [lo, hi): {least, greatest} normalized value, as value_ranges.
glm::dvec2 value_range_over(const Volume& volume, glm::ivec3 lo, glm::ivec3 hi);

}  // namespace strata
