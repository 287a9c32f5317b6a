#pragma once
// `strata render --mpi` under mpirun: every rank renders its own kd subtree of bricks on its own
// logical devices, blends them into one layer and composites across ranks with a sort-last strategy
// (compositor/strategies/) over MPI, each stereo eye in its own visibility order; rank 0 writes the
// views and the stats. A raw volume file is read by offset, each rank its own box (cluster_volume.hpp,
// docs/cluster.md).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <strata/partition/residency.hpp>
#include <strata/core/scene.hpp>

namespace strata::app {

struct ClusterRenderRequest {
  std::vector<std::string> outputs;
  std::string stats;
  std::string frames = "1";  // a count or "all" (frame_plan.hpp)
  bool quiet = false;
  int devices = 1;  // per rank
  int bricks_per_device = 1;
  std::string composite = "auto";  // direct, binary-swap, radix-k, auto
  int radix_k = 4;
  Residency residency = Residency::automatic;  // time-varying volumes (docs/time-varying.md)
  int prefetch = 2;
  Partition partition = Partition::bricks;
  std::optional<std::uint64_t> device_memory;
  std::function<Scene()> prepare_scene;  // may throw InputError: called after MPI is up, on every rank
};

// MPI_Init to MPI_Finalize. Returns the exit code; bad input (the same on every rank) is reported once,
// by rank 0; any other failure aborts every rank (MPI_Abort), since the others would wait forever.
int run_cluster_render(const ClusterRenderRequest& request);

}  // namespace strata::app
