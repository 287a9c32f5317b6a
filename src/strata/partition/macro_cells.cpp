#include "strata/partition/macro_cells.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "strata/partition/value_ranges.hpp"

namespace strata {
namespace {

// The voxels [first, last] samples in cell c read with either filter, clamped to n voxels.
std::pair<int, int> cell_voxels(int c, int n) {
  return {std::max(c * kMacroCellSize - 2, 0), std::min((c + 1) * kMacroCellSize + 1, n - 1)};
}

}  // namespace

int macro_cells(int voxels) { return std::max((voxels + kMacroCellSize - 1) / kMacroCellSize, 1); }

glm::ivec3 macro_cells(glm::ivec3 size) { return {macro_cells(size.x), macro_cells(size.y), macro_cells(size.z)}; }

MacroCellGrid macro_cell_ranges(const Volume& volume, const BrickRegion& region) {
  const glm::ivec3 size = region.resident_hi - region.resident_lo;
  std::array<std::vector<VoxelSpan>, 3> spans;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < macro_cells(size[a]); ++c) {
      auto [first, last] = cell_voxels(c, size[a]);
      spans[std::size_t(a)].push_back({region.resident_lo[a] + first, region.resident_lo[a] + last});
    }
  BoxValueRanges ranges = value_ranges(volume, spans);
  MacroCellGrid grid{ranges.boxes, std::move(ranges.lo), std::move(ranges.hi), std::move(ranges.zero)};
  // The shader maps the texel 0 to 0 * scale + offset, which is the float offset itself.
  grid.zero_value = volume.type == VoxelType::float32 ? float(volume.texture_value_scale_offset().y) : 0.0f;
  return grid;
}

std::vector<std::uint8_t> classify_macro_cells(const MacroCellGrid& grid, const Transparency& transparency) {
  bool zero_point = transparency.point_value_transparent(grid.zero_value);
  bool zero_segment = transparency.segment_value_transparent(grid.zero_value);
  std::vector<std::uint8_t> occupancy(grid.lo.size());
  for (std::size_t c = 0; c < occupancy.size(); ++c) {
    bool finite = std::isfinite(grid.lo[c]) && std::isfinite(grid.hi[c]);
    bool empty_point = grid.zero[c] ? zero_point : finite && transparency.points_transparent(grid.lo[c], grid.hi[c]);
    bool empty_segment = grid.zero[c] ? zero_segment : finite && transparency.segments_transparent(grid.lo[c], grid.hi[c]);
    occupancy[c] = empty_point && empty_segment ? 0 : empty_point ? kEmptyForPointSamples : 255;
  }
  return occupancy;
}

}  // namespace strata
