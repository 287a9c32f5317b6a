#include "strata/render/occupancy_classifier.hpp"

#include "strata/partition/macro_cells.hpp"

namespace strata {

VkExtent3D OccupancyClassifier::extent(const BrickRegion& region) {
  glm::ivec3 cells = macro_cells(region.resident_hi - region.resident_lo);
  return {uint32_t(cells.x), uint32_t(cells.y), uint32_t(cells.z)};
}

std::vector<std::uint8_t> OccupancyClassifier::classify(const Volume& volume, const BrickRegion& region) const {
  return classify_macro_cells(macro_cell_ranges(volume, region), transparency_);
}

}  // namespace strata
