#include "strata/partition/brick_emptiness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>


namespace strata {
namespace {

// The raw minimum and maximum over the resident box, one row at a time: a pass over a step must stay
// cheap beside its upload. Returns false when a value is not finite.
template <class T>
bool raw_range(const Volume& volume, const BrickRegion& region, double& lo, double& hi) {
  T min_value = std::numeric_limits<T>::max(), max_value = std::numeric_limits<T>::lowest();
  const int row = region.resident_hi.x - region.resident_lo.x;
  bool finite = true;
  for (int z = region.resident_lo.z; z < region.resident_hi.z; ++z)
    for (int y = region.resident_lo.y; y < region.resident_hi.y; ++y) {
      const std::byte* src = volume.voxels().data() +
                             volume.index(std::size_t(region.resident_lo.x), std::size_t(y), std::size_t(z)) * sizeof(T);
      for (int x = 0; x < row; ++x) {
        T v;
        std::memcpy(&v, src + std::size_t(x) * sizeof(T), sizeof(T));
        if constexpr (std::is_floating_point_v<T>) finite = finite && std::isfinite(v);
        min_value = std::min(min_value, v);
        max_value = std::max(max_value, v);
      }
    }
  lo = double(min_value);
  hi = double(max_value);
  return finite;
}

}  // namespace

bool step_brick_empty(const Volume& volume, const Transparency& transparency, const BrickRegion& region) {
  double lo = 0.0, hi = 0.0;
  bool finite = true;
  switch (volume.type) {
    case VoxelType::uint8: raw_range<std::uint8_t>(volume, region, lo, hi); break;
    case VoxelType::uint16: raw_range<std::uint16_t>(volume, region, lo, hi); break;
    case VoxelType::int16: raw_range<std::int16_t>(volume, region, lo, hi); break;
    case VoxelType::float32: finite = raw_range<float>(volume, region, lo, hi); break;
  }
  if (!finite) return false;  // the sampler would spread a NaN into its neighbours
  const ValueMap map = volume.value_map();
  lo = map(lo), hi = map(hi);
  return transparency.transparent(lo, hi);
}

}  // namespace strata
