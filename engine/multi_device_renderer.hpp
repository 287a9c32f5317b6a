#pragma once
// Sort-last rendering on several logical devices. A kd-tree (BrickPartition) cuts the volume into
// bricks of balanced cost; each device holds only its bricks plus ghost layers and renders them, on
// its own host thread, into partial images over each brick's screen footprint. Empty bricks are
// neither uploaded nor dispatched. A device that fails mid-frame (device lost, out of memory) is
// dropped and its bricks go to the survivors, so the frame still completes with the same image.
// Compositing the partials is the compositor's job (compositor/).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "brick_partition.hpp"
#include "camera.hpp"
#include "partial_image.hpp"
#include "scene.hpp"
#include "transfer_function.hpp"
#include "volume.hpp"
#include "vulkan/device.hpp"
#include "vulkan/instance.hpp"

namespace strata {

enum class FaultKind { device_lost, out_of_memory };

// A failure injected for tests: the device with this index fails when it starts rendering frame
// `frame` (counted from 0).
struct FaultInjection {
  FaultKind kind = FaultKind::device_lost;
  int device = 0;
  int frame = 0;
};

// STRATA_FAULT=device-lost:K or out-of-memory:K; nothing when unset. Throws InputError when malformed.
std::optional<FaultInjection> fault_from_environment();

struct MultiDeviceOptions {
  int devices = 1;  // on this rank
  int bricks_per_device = 1;
  std::optional<FaultInjection> fault;  // device index on this rank
  // Sort-last across processes: one kd-tree of ranks * devices * bricks_per_device bricks, built the
  // same on every rank, with each rank's bricks one subtree (BrickPartition's group_size): rank r
  // renders bricks [r * devices * bricks_per_device, (r + 1) * devices * bricks_per_device) only.
  // Hook for a time-range partition: a rank would then own time steps, not bricks.
  int rank = 0;
  int ranks = 1;
};

// The bricks a rank renders under `options`: [first, last).
std::pair<int, int> rank_bricks(const MultiDeviceOptions& options, int rank);

struct MultiDeviceFrame {
  std::vector<PartialImage> partials;  // indexed by brick id; empty bricks and other ranks' have an empty rect
  std::vector<PartialImage> second_eye_partials;  // stereo: the right eye's, indexed likewise
  double render_ms = 0.0;              // wall time until every device finished its bricks
  double readback_ms = 0.0;            // summed over bricks
  uint64_t samples = 0;
  std::vector<std::string> events;     // what happened (devices dropped, bricks moved)
};

class MultiDeviceRenderer {
 public:
  MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume, const TransferFunction& transfer_function,
                      MultiDeviceOptions options);
  // With a partition built elsewhere (from a coarse cost grid, when `volume` holds only this rank's
  // bricks and ghosts: Volume::data_lo): ranks * devices * bricks_per_device bricks, each rank's one
  // subtree. Throws std::invalid_argument for another brick count.
  MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume, const TransferFunction& transfer_function,
                      BrickPartition partition, MultiDeviceOptions options);
  ~MultiDeviceRenderer();

  MultiDeviceFrame render(const CameraRays& rays, int width, int height, const RenderSettings& settings);
  // A stereo pair (left, right) in one dispatch per brick, sharing the resident bricks.
  MultiDeviceFrame render(std::span<const CameraRays> eyes, int width, int height, const RenderSettings& settings);

  const BrickPartition& partition() const { return partition_; }
  int devices_alive() const;
  int devices_lost() const;
  int uploads() const;     // bricks uploaded, over all devices and frames
  int dispatches() const;  // brick dispatches, over all devices and frames
  std::string device_name() const;
  // The first surviving device: where the final image is composited on the GPU path.
  vk::Device& final_image_device() const;

 private:
  struct Worker;
  void assign(int brick, Worker& worker);
  void reassign_bricks_of(Worker& failed, std::vector<std::string>& events);

  const Volume& volume_;
  const TransferFunction& transfer_function_;
  BrickPartition partition_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::optional<FaultInjection> fault_;
  int frames_rendered_ = 0;
};

}  // namespace strata
