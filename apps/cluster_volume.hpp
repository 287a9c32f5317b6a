#pragma once
// The volume one cluster rank renders from (docs/cluster.md). A file that can be read by offset is
// never read whole: the ranks scan a z-slab each for the coarse cost grid, exchange it, build the
// same partition from it, and each reads only the box of its own bricks plus ghost layers. Generated
// volumes, and files that cannot be read by offset (gzip, zlib, NetCDF), are made whole on every rank.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <strata/partition/brick_partition.hpp>
#include "cluster_agreement.hpp"
#include <strata/render/multi_device_renderer.hpp>
#include <strata/core/scene.hpp>
#include <strata/core/volume.hpp>

namespace strata::app {

struct ClusterVolume {
  Volume volume;                            // whole, or this rank's box (Volume::data_lo)
  std::optional<BrickPartition> partition;  // built from the coarse grid; unset: build from `volume`
  std::uint64_t bytes_read = 0;             // voxel bytes this rank took from the file (decompressed)
  std::uint64_t volume_bytes = 0;           // one whole time step of the file, stored
  std::vector<std::string> warnings;        // the same on every rank: print once
  SampleReach reach;                        // of the scene's settings at the volume's spacing: the
                                            // ghost layers read, and MultiDeviceOptions::reach
};

// Called by every rank, in steps of `agreement`: AgreedFailure on every rank when any rank cannot
// read its part (or reads a volume of another shape, or another way), so that no rank waits for
// one that gave up. A "files" scene of one step reads that step's file.
ClusterVolume load_cluster_volume(const Scene& scene, const MultiDeviceOptions& options, RankAgreement& agreement);

}  // namespace strata::app
