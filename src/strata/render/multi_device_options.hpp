#pragma once
// How MultiDeviceRenderer (multi_device_renderer.hpp) splits the work: devices, bricks, ranks,
// residency of time steps, injected faults, and the caller's cancel flag and upload progress.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "strata/core/clipping.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/residency.hpp"

namespace strata::vk {
class Device;
}

namespace strata {

enum class FaultKind { device_lost, out_of_memory };

// Failures injected for tests: each listed device (an index on this rank) fails when it starts
// rendering frame `frame` (counted from 0). The command line reads them from STRATA_FAULT
// (apps/fault_injection.hpp); the engine reads no environment.
struct FaultInjection {
  FaultKind kind = FaultKind::device_lost;
  std::vector<int> devices;
  int frame = 0;
};

struct MultiDeviceOptions {
  int devices = 1;  // on this rank
  int bricks_per_device = 1;
  std::optional<FaultInjection> fault;  // device indices on this rank
  // Sort-last across processes: one kd-tree of ranks * devices * bricks_per_device bricks, built the
  // same on every rank, with each rank's bricks one subtree (BrickPartition's group_size): rank r
  // renders bricks [r * devices * bricks_per_device, (r + 1) * devices * bricks_per_device) only.
  int rank = 0;
  int ranks = 1;
  Residency residency = Residency::automatic;
  int prefetch = 2;  // async: steps uploaded ahead of the one rendering
  Partition partition = Partition::bricks;
  // Bytes of volume data per device, the brick slots' texels (what MultiDeviceRenderer::device_memory
  // counts as volume); default: its heap. Occupancy grids, staging, tables and outputs are not budgeted.
  std::optional<std::uint64_t> device_memory;
  std::uint64_t staging_slot_bytes = 4u << 20;  // each slot of a device's staging ring (transfer_queue.hpp)
  // How far past its box each brick is read and held (ghost layers): at least what the settings of
  // every render need, sample_reach(settings, spacing); render throws std::invalid_argument otherwise.
  SampleReach reach;
  // The crop box and planes every render will use (core/clipping.hpp): bricks they remove entirely
  // are empty, never uploaded nor dispatched. With clipping here, a render's settings must clip alike
  // (render throws std::invalid_argument otherwise); without, a render may clip as it likes.
  Clipping clip;
  // Set from any thread to abandon the frame (or the start-up uploads) in progress: checked before
  // each brick's dispatch and each step's upload, it makes the constructor or the render call throw
  // Cancelled (core/errors.hpp). Nothing is left half done: once the flag is cleared, the next render
  // works and gives the image it would have given. The flag must outlive the renderer.
  const std::atomic<bool>* cancel = nullptr;
  // Upload progress, (done, total) brick uploads, in bursts (render/upload_progress.hpp): start-up,
  // the steps a frame uploads, the async prefetch. Called from any of the renderer's threads, one call
  // at a time; it must not call the renderer.
  std::function<void(int done, int total)> on_upload;
  // The caller's devices (an application's adopted VkDevice, or a vk::Device it made, device.hpp),
  // devices 0 to size - 1 (at most `devices`); Strata creates the rest. Borrowed: each must outlive
  // the renderer.
  std::vector<vk::Device*> adopted_devices;
};

// The bricks a rank renders under `options`: [first, last).
std::pair<int, int> rank_bricks(const MultiDeviceOptions& options, int rank);

}  // namespace strata
