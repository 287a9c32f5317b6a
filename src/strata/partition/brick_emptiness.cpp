#include "strata/partition/brick_emptiness.hpp"

#include <cmath>

#include "strata/partition/value_ranges.hpp"

namespace strata {

bool step_brick_empty(const Volume& volume, const Transparency& transparency, const BrickRegion& region) {
  // One range over the resident box: a pass over a step must stay cheap beside its upload.
  const glm::dvec2 range = value_range_over(volume, region.resident_lo, region.resident_hi);
  // A voxel that is not finite: the sampler would spread a NaN into its neighbours.
  if (!std::isfinite(range.x) || !std::isfinite(range.y)) return false;
  return transparency.transparent(range.x, range.y);
}

}  // namespace strata
