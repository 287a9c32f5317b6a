#pragma once
// Where the time steps of a time-varying volume live on a device, and how many fit. A device holds
// each of its bricks in a number of slots (RayCaster): `cache` keeps every step it renders resident,
// `stream` uploads each step into one slot and then renders it, `async` keeps a ring of prefetch + 1
// slots, filled on the transfer queue by an uploader thread while the step before renders. The memory
// budget counts the volume slots only (outputs and tables are small beside them), each at the size
// the driver allocates for it; vk/device_memory.hpp counts what was really allocated.
#include <cstdint>
#include <string>
#include <utility>

namespace strata {

enum class Residency { automatic, cache, stream, async };
enum class Partition { bricks, time };

std::string to_string(Residency residency);
std::string to_string(Partition partition);
// "auto", "cache", "stream", "async"; throws std::invalid_argument.
Residency parse_residency(const std::string& name);
// "bricks", "time"; throws std::invalid_argument.
Partition parse_partition(const std::string& name);

// --partition time: the steps [first, last) of device `device` of rank `rank`, out of `steps`. Ranks
// get contiguous ranges as even as the division allows, and each rank's devices split its range
// again. The renderer and the cluster's frame exchange both use this one division.
std::pair<int, int> time_partition_range(int steps, int rank, int ranks, int device, int devices);

struct ResidencyPlan {
  Residency mode = Residency::cache;  // never automatic
  int slots = 1;                      // per brick
  std::uint64_t step_bytes = 0;       // one step of the bricks of the device holding the most
  std::string note;                   // a choice made for the user (auto, a ring shrunk to fit), or empty
};

// Throws InputError when one brick's resident voxels with their ghost layers, `brick_bytes`, exceed
// `budget`: no residency could hold it. The message is plan_residency's for a step that does not fit
// (`step_bytes`, the device's share of one step, on `device`), followed by the smallest budget, in
// whole MiB as --device-memory takes it, that holds the brick. `at_least`: brick_bytes is only a
// lower bound (judged before the partition is built, from an even share), and the message says so.
void check_brick_fits(std::uint64_t brick_bytes, std::uint64_t step_bytes, std::uint64_t budget, int device,
                      bool at_least = false);

// `steps`: the time steps the device renders; `step_bytes`: one step of its bricks' slots, as the
// device allocates them (the renderer asks the driver; the preflight, before any device, counts texels);
// `budget`: bytes the device may use for them. automatic is cache when every step fits, else async.
// async shrinks its ring to what fits (down to stream). Throws InputError (scene.hpp) when even one
// step does not fit, or cache was asked for and the steps do not, saying what would fit.
ResidencyPlan plan_residency(Residency mode, int prefetch, int steps, std::uint64_t step_bytes,
                             std::uint64_t budget, int device);

}  // namespace strata
