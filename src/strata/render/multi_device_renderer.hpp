#pragma once
// Sort-last rendering on several logical devices. A kd-tree (BrickPartition) cuts the volume into
// bricks of balanced cost; each device holds only its bricks plus ghost layers and renders them, on
// its own host thread, into partial images over each brick's screen footprint. Empty bricks are
// neither uploaded nor dispatched. A device that fails mid-frame (device lost, out of memory) is
// dropped and its bricks go to the survivors, so the frame still completes with the same image.
// Compositing the partials is the compositor's job (composite/); Renderer (renderer.hpp) does both.
//
// Time-varying volumes (VolumeSequence): the partition is built once, from the first step, and every
// step of every brick is judged empty or not again before it is uploaded. `--partition bricks` splits
// each step across the devices; `--partition time` gives each device a contiguous range of steps,
// which it renders whole. Residency (residency.hpp) decides how many steps of a brick a device holds;
// in async mode an uploader thread per device fills the next steps on the transfer queue while the
// current one renders.
//
// Parts (each its own file): DevicePool (the devices, a persistent worker thread each, failover),
// DeviceLane (a device's ray caster and bricks), assign_bricks (which device holds which brick),
// StepRing (the time steps resident in a device's slots, and its async uploader), BrickLayout (the
// bricks' regions and emptiness), and the two schedulers (schedulers.hpp). This class composes them.
//
// Threads: one worker per device, created with the renderer and fed each frame; in async residency
// one uploader per device besides. No frame creates a thread. The renderer itself is used from one
// thread at a time; MultiDeviceOptions::cancel may be set from any thread.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "strata/core/camera.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"
#include "strata/io/volume_sequence.hpp"
#include "strata/partition/brick_partition.hpp"
#include "strata/partition/residency.hpp"
#include "strata/render/multi_device_frame.hpp"
#include "strata/render/multi_device_options.hpp"
#include "strata/vk/device.hpp"
#include "strata/vk/instance.hpp"

namespace strata {

class BrickLayout;
struct SampleLevelGrid;
class DevicePool;
class UploadProgress;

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
  // The same, frames returned in the order of `steps`. Every render throws Cancelled once it sees the
  // options' cancel flag (frames already given to on_frame stay given); the next render, with the flag
  // cleared, works as if the cancelled one had not been asked for.
  std::vector<MultiDeviceFrame> render_steps(std::span<const int> steps, std::span<const CameraRays> eyes, int width,
                                             int height, const RenderSettings& settings);
  // Adaptive sampling's global level grid (partition/sample_levels.hpp) on every device: renders with
  // render.max_level > 0 need it. Call between frames. Time-varying volumes: the caller's choice of
  // grid (one step's, or built from a volume standing for all of them) serves every step.
  void set_sample_levels(const SampleLevelGrid& grid);
  // Another transfer function on the same partition and the same resident bricks: each device's
  // tables and occupancy grids are rewritten, the bricks are judged again, and only bricks that were
  // empty and now are not are uploaded (to the device the partition gave them, or the first device
  // alive). The image equals a new renderer's with this function (sort-last is exact for any
  // partition); only the load balance may be worse. Static volumes under Partition::bricks only:
  // returns false, changing nothing, for the others (make a new renderer). The transfer function must
  // stay where the one given at construction was (the devices refer to it). Between frames.
  bool set_transfer_function(const TransferFunction& transfer_function);
  // Another clipping (MultiDeviceOptions::clip) on the same partition: bricks it removes stay
  // resident and are skipped; bricks it shows again are uploaded (a static volume's now, a
  // time-varying one's with their steps). Partition::bricks only: returns false, changing nothing,
  // under Partition::time. Between frames.
  bool set_clip(const Clipping& clip);
  int steps() const { return sequence_.steps(); }
  Partition partition_mode() const { return partition_mode_; }
  const ResidencyPlan& residency() const { return plan_; }
  std::vector<std::string> notes() const { return notes_; }  // choices made for the user, said once
  // What Strata has allocated on each device of this rank so far (vk/device_memory.hpp), by device
  // index, dropped devices included: the brick slots' texels, which the budget covers, and the total.
  std::vector<vk::MemoryCounts> device_memory() const;
  // The volume bytes per device that the residency was planned within: --device-memory, or the first
  // device's largest device-local heap.
  std::uint64_t device_budget() const { return budget_; }
  // How each device uploads (its transfer queue), one line per device.
  std::vector<std::string> transfer_queue_descriptions() const;

  const BrickPartition& partition() const;
  // Whether a brick is clipped away (MultiDeviceOptions::clip) or, of a static volume, empty for the
  // transfer function within the options' reach: neither uploaded nor dispatched, its partial always
  // empty. A time-varying volume's bricks that are not clipped away are judged step by step.
  bool brick_empty(int brick) const;
  // Whether the options' clipping removes the brick entirely (it is then empty, brick_empty).
  bool brick_clipped(int brick) const;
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
  MultiDeviceRenderer(const vk::Instance& instance, std::unique_ptr<VolumeSequence> owned,
                      const VolumeSequence* sequence, const TransferFunction& transfer_function,
                      std::optional<BrickPartition> partition, MultiDeviceOptions options);
  void create_lanes(const TransferFunction& transfer_function, const MultiDeviceOptions& options);
  void assign_initial_bricks(const MultiDeviceOptions& options);
  void fill_initial_slots();
  void check_request(std::span<const int> steps, const RenderSettings& settings) const;
  // Bricks the layout now renders that no device holds: each to the device the partition gave it, or
  // the first alive; a static volume's uploaded now.
  void hold_shown_bricks(const std::vector<int>& shown);

  std::unique_ptr<VolumeSequence> owned_sequence_;  // a static volume wrapped as one step
  const VolumeSequence& sequence_;
  Partition partition_mode_ = Partition::bricks;
  std::unique_ptr<BrickLayout> layout_;
  std::pair<int, int> judged_{0, 0};  // this rank's bricks that the layout judges (static volumes)
  std::vector<int> owner_;            // by brick id: the device the partition gave it
  ResidencyPlan plan_;
  std::uint64_t budget_ = 0;
  std::vector<std::string> notes_;
  std::unique_ptr<UploadProgress> progress_;
  std::unique_ptr<DevicePool> pool_;  // declared last: its threads and lanes use everything above
};

}  // namespace strata
