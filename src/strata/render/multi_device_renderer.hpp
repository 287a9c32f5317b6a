#pragma once
// Sort-last rendering on several logical devices. A kd-tree (BrickPartition) cuts the volume into
// bricks of balanced cost; each device holds only its bricks plus ghost layers and renders them, on
// its own host thread, into partial images over each brick's screen footprint. Empty bricks are
// neither uploaded nor dispatched. A device that fails mid-frame (device lost, out of memory) is
// dropped and its bricks go to the survivors, so the frame still completes with the same image.
// Compositing the partials is the compositor's job (compositor/).
//
// Time-varying volumes (VolumeSequence): the partition is built once, from the first step, and every
// step of every brick is judged empty or not again before it is uploaded. `--partition bricks` splits
// each step across the devices; `--partition time` gives each device a contiguous range of steps,
// which it renders whole. Residency (residency.hpp) decides how many steps of a brick a device holds;
// in async mode an uploader thread per device fills the next steps on the transfer queue while the
// current one renders.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "strata/partition/brick_partition.hpp"
#include "strata/core/camera.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/residency.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/partition/transparency.hpp"
#include "strata/core/volume.hpp"
#include "strata/io/volume_sequence.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/instance.hpp"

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
  std::optional<std::uint64_t> device_memory;  // bytes of volume data per device; default: its heap
  std::uint64_t staging_slot_bytes = 4u << 20;  // each slot of a device's staging ring (transfer_queue.hpp)
  // How far past its box each brick is read and held (ghost layers): at least what the settings of
  // every render need, sample_reach(settings, spacing); render throws std::invalid_argument otherwise.
  SampleReach reach;
};

// The bricks a rank renders under `options`: [first, last).
std::pair<int, int> rank_bricks(const MultiDeviceOptions& options, int rank);

struct MultiDeviceFrame {
  int step = 0;                        // the time step rendered
  int device = -1;                     // --partition time: the device that rendered it
  std::vector<PartialImage> partials;  // indexed by brick id; empty bricks and other ranks' have an empty rect
  std::vector<PartialImage> second_eye_partials;  // stereo: the right eye's, indexed likewise
  double render_ms = 0.0;              // wall time until every device finished its bricks
  double readback_ms = 0.0;            // summed over bricks
  double upload_wait_ms = 0.0;         // the longest any device waited for this step's uploads
  uint64_t uploaded_bytes = 0;         // texels uploaded since the previous frame, all devices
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
  // A time-varying volume; the sequence must outlive the renderer. Throws InputError when the steps do
  // not fit the memory budget as the residency asks.
  MultiDeviceRenderer(const vk::Instance& instance, const VolumeSequence& sequence,
                      const TransferFunction& transfer_function, MultiDeviceOptions options);
  ~MultiDeviceRenderer();

  MultiDeviceFrame render(const CameraRays& rays, int width, int height, const RenderSettings& settings);
  // A stereo pair (left, right) in one dispatch per brick, sharing the resident bricks.
  MultiDeviceFrame render(std::span<const CameraRays> eyes, int width, int height, const RenderSettings& settings);
  // Time step `step` (0 <= step < steps()).
  MultiDeviceFrame render_step(int step, std::span<const CameraRays> eyes, int width, int height,
                               const RenderSettings& settings);
  // Several steps: with --partition bricks one after another on every device; with --partition time
  // each by the device that owns it, the devices in parallel. Each frame goes to on_frame with its
  // index in `steps` as soon as it is done, from one thread at a time (with --partition time, frames
  // of different devices arrive interleaved).
  using FrameCallback = std::function<void(std::size_t index, MultiDeviceFrame&& frame)>;
  void render_steps(std::span<const int> steps, std::span<const CameraRays> eyes, int width, int height,
                    const RenderSettings& settings, const FrameCallback& on_frame);
  // The same, frames returned in the order of `steps`.
  std::vector<MultiDeviceFrame> render_steps(std::span<const int> steps, std::span<const CameraRays> eyes, int width,
                                             int height, const RenderSettings& settings);
  int steps() const { return sequence_.steps(); }
  Partition partition_mode() const { return partition_mode_; }
  const ResidencyPlan& residency() const { return plan_; }
  std::vector<std::string> notes() const { return notes_; }  // choices made for the user, said once
  // How each device uploads (its transfer queue), one line per device.
  std::vector<std::string> transfer_queue_descriptions() const;

  const BrickPartition& partition() const { return partition_; }
  // Whether a brick of a static volume is empty for the transfer function within the options' reach:
  // neither uploaded nor dispatched, its partial always empty. False for time-varying volumes, whose
  // bricks are judged step by step.
  bool brick_empty(int brick) const;
  int empty_bricks() const;
  int devices_alive() const;
  int devices_lost() const;
  int uploads() const;     // bricks uploaded, over all devices and frames
  int dispatches() const;  // brick dispatches, over all devices and frames
  std::string device_name() const;
  // The first surviving device: where the final image is composited on the GPU path. It changes when
  // that device is dropped; the one before stays valid (idle) until the renderer is destroyed, so
  // whatever a caller made on it can still be destroyed first.
  vk::Device& final_image_device() const;

 private:
  struct Worker;
  MultiDeviceRenderer(const vk::Instance& instance, std::unique_ptr<VolumeSequence> owned,
                      const VolumeSequence* sequence, const TransferFunction& transfer_function,
                      std::optional<BrickPartition> partition, MultiDeviceOptions options);
  void assign(int brick, Worker& worker);
  void reassign_bricks_of(Worker& failed, std::vector<std::string>& events);
  void retire(Worker& failed);
  void plan_slots(const MultiDeviceOptions& options);
  void judge_static_emptiness(const MultiDeviceOptions& options);
  void fill_initial_slots();
  int slot_of(const Worker& worker, int step) const;
  std::vector<int> steps_after(const Worker& worker, int step) const;
  bool brick_empty_at(int brick_id, const Volume& volume) const;
  void upload_step(Worker& worker, int step);
  void start_prefetch(Worker& worker, int step);
  void render_on(Worker& worker, int step, std::span<const CameraRays> eyes, int width, int height,
                 const RenderSettings& settings, MultiDeviceFrame& frame, std::mutex& mutex);
  MultiDeviceFrame render_bricks(int step, std::span<const CameraRays> eyes, int width, int height,
                                 const RenderSettings& settings);
  void render_time_ranges(std::span<const int> steps, std::span<const CameraRays> eyes, int width, int height,
                          const RenderSettings& settings, const FrameCallback& on_frame);
  Worker& owner_of(int step);

  std::unique_ptr<VolumeSequence> owned_sequence_;  // a static volume wrapped as one step
  const VolumeSequence& sequence_;
  const Volume& volume_;  // description of every step: dims, spacing, type; no voxels
  const TransferFunction& transfer_function_;
  const Transparency transparency_;  // judges each step's bricks (read-only: uploader threads share it)
  SampleReach reach_;
  BrickPartition partition_;
  std::vector<bool> empty_;  // static volumes: brick_empty, by brick id
  Partition partition_mode_ = Partition::bricks;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::optional<FaultInjection> fault_;
  ResidencyPlan plan_;
  int prefetch_ = 0;
  std::vector<std::string> notes_;
  int frames_rendered_ = 0;
};

}  // namespace strata
