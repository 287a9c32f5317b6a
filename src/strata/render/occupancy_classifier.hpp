#pragma once
// Upload-time classification for empty-space skipping: each brick slot's macro cells (8^3 voxels,
// partition/macro_cells.hpp) judged against the transfer function as a step is uploaded, into the
// occupancy grid the shader reads beside the voxels. Read-only after construction, so uploader
// threads share it.
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"
#include "strata/partition/transparency.hpp"

namespace strata {

class OccupancyClassifier {
 public:
  explicit OccupancyClassifier(const TransferFunction& transfer_function) : transparency_(transfer_function) {}

  // The occupancy image's size for a region: its macro cells per axis.
  static VkExtent3D extent(const BrickRegion& region);
  // One byte per macro cell of the region's resident box of `volume`, x fastest (macro_cells.hpp).
  // Costs a pass over the resident voxels. Thread-safe.
  std::vector<std::uint8_t> classify(const Volume& volume, const BrickRegion& region) const;

 private:
  const Transparency transparency_;
};

}  // namespace strata
