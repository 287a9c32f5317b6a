#pragma once
// strata::Renderer, the engine's frame: a volume's bricks ray cast on N logical devices
// (MultiDeviceRenderer), each eye's partial images put in visibility order and composited, on the
// host, on a device, or across ranks through a Communicator. It is Strata's one frame loop: the
// `strata` command, the viewer, the cluster renderer and the examples all render through it.
//
// Owns: the MultiDeviceRenderer (devices, bricks, pipelines, upload threads), a copy of the transfer
// function, the GPU compositor when options.blend is gpu, and the compositing strategy's buffers.
// Borrows, for its whole life: the vk::Instance, the Volume or VolumeSequence (and the voxel memory a
// borrowed volume points to), options.communicator, options.adopted_devices, and every ImageTarget
// device it has rendered into (it keeps a staging buffer on each: image_delivery.hpp).
//
// Threads: one thread at a time calls everything but cancel(), which any thread may call while a
// frame renders. render_steps calls on_frame from one thread at a time; with Partition::time that is
// whichever device thread finished the frame. options.progress is called likewise.
//
// Throws: InputError for a request the volume or devices cannot do (a step below the smallest the
// eyes allow, steps out of range, data that does not fit the budget); Cancelled after cancel();
// VulkanError from Vulkan, with DeviceLost or OutOfDeviceMemory (vk/vk_check.hpp) only when no
// device is left (a device that fails mid-frame is dropped and its bricks move to the survivors, so
// the frame still completes with the same image: Frame::stats.events says so).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "strata/composite/communicator.hpp"
#include "strata/composite/strategy_selector.hpp"
#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/core/progress.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"
#include "strata/io/volume_sequence.hpp"
#include "strata/render/image_delivery.hpp"
#include "strata/render/multi_device_renderer.hpp"
#include "strata/render/views.hpp"
#include "strata/vk/instance.hpp"

namespace strata {

enum class Blend { cpu, gpu };  // where one process blends its partials: host threads, or a compute shader

struct RendererOptions {
  int devices = 1;  // logical devices on this process: at least adopted_devices.size()
  // Render on the caller's devices (a vk::Device adopting an application's VkDevice, vk/device.hpp,
  // or one the caller made, such as a viewer's presenting device) as devices 0, 1, ...; Strata creates
  // the rest of `devices` (none when `devices` <= their number). Borrowed: each must outlive the
  // Renderer.
  std::vector<vk::Device*> adopted_devices;
  int bricks_per_device = 1;
  Residency residency = Residency::automatic;  // time-varying volumes (residency.hpp)
  int prefetch = 2;
  Partition partition = Partition::bricks;
  // Bytes of volume data per device, the brick slots' texels (what MultiDeviceRenderer::device_memory
  // counts as volume); default: its heap. Occupancy grids, staging, tables and outputs are not budgeted.
  std::optional<std::uint64_t> device_memory;
  Blend blend = Blend::cpu;
  // The settings the frames will use, for the ghost layers each brick holds (sample_reach); a frame
  // whose settings reach further makes the bricks again, once. Their clipping (settings.clip) decides
  // which bricks are held at all: a frame that clips otherwise makes the bricks again for its own.
  RenderSettings settings;
  // Sort-last across processes: every rank constructs a Renderer over the same communicator, with
  // the same options and view; rank 0's frames hold the image. Partition::bricks composites each
  // frame across the ranks with `strategy`; Partition::time renders each rank's own steps, composited
  // on the rank, for the caller to gather.
  Communicator* communicator = nullptr;
  StrategyChoice strategy{StrategyKind::direct, 4};
  bool keep_partials = false;  // Frame::partials: each brick's image, for partial files
  bool tint_bricks = false;    // `--debug bricks`: each brick's partial tinted by its id
  std::optional<FaultInjection> fault;  // tests: devices that fail at a given frame
  ProgressCallback progress;
};

// What the devices of a Renderer with `options` are given (preflight checks a scene against these
// before anything is made); the renderer adds its reach, cancel flag and upload progress.
MultiDeviceOptions multi_device_options(const RendererOptions& options);

struct FrameStats {
  double render_ms = 0.0;       // until every device has its partials in host memory
  double readback_ms = 0.0;     // of which copies out of mapped memory, summed over bricks
  double composite_ms = 0.0;    // this process's blend, and the exchange across ranks
  double upload_wait_ms = 0.0;  // the longest any device waited for this step's uploads
  std::uint64_t uploaded_bytes = 0;  // texels uploaded since the previous frame
  std::uint64_t samples = 0;         // volume samples taken, all devices
  std::uint64_t bytes_sent = 0;      // by this rank's compositing exchange
  std::vector<std::string> events;   // devices dropped, bricks moved
};

struct Frame {
  int index = 0;  // in the steps asked for
  int step = 0;   // the time step shown
  // Linear premultiplied RGBA32F, one per eye (mono; or left, right), view.width x view.height. Across
  // ranks with Partition::bricks, on rank 0 only (empty elsewhere).
  std::vector<Image> eyes;
  // keep_partials: per eye, every brick's partial (indexed by brick id; other ranks' and empty bricks'
  // have an empty rect).
  std::vector<std::vector<PartialImage>> partials;
  FrameStats stats;
};

class Renderer {
 public:
  // A static volume. Uploads its non-empty bricks before returning.
  Renderer(const vk::Instance& instance, const Volume& volume, const TransferFunction& transfer_function,
           RendererOptions options = {});
  // A time-varying volume (a static one is a sequence of one step).
  Renderer(const vk::Instance& instance, const VolumeSequence& sequence, const TransferFunction& transfer_function,
           RendererOptions options = {});
  // Across ranks, a volume that holds only this rank's bricks and their ghosts (Volume::data_lo), with
  // the partition every rank built the same (BrickPartition::build from a coarse cost grid).
  Renderer(const vk::Instance& instance, const Volume& volume, const TransferFunction& transfer_function,
           BrickPartition partition, RendererOptions options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // One frame of view.step.
  Frame render(const View& view);
  // The same into `frame`, whose images are reused (no new pages for every frame).
  void render(const View& view, Frame& frame);
  // The frame render(view) gives, its eye target.eye copied into the application's VkImage on
  // target.device, with the synchronization ImageTarget states (image_delivery.hpp): Strata waits for
  // target.wait if given and for nothing else of the application's, and signals target.signal with
  // target.signal_value once the image is written and in target.final_layout. Returns when the copy
  // is submitted, without waiting for it (a frame waits on the host only for the previous frame's copy
  // on the same device, whose staging buffer it reuses). Returns the frame's statistics. Throws
  // std::invalid_argument for a target it cannot use (before rendering), or on a rank without the
  // image; otherwise as render().
  FrameStats render_into(const View& view, const ImageTarget& target);
  // Several steps (with Partition::time each by the device that owns it, in parallel); each frame
  // goes to on_frame as soon as it is done.
  using FrameCallback = std::function<void(Frame& frame)>;
  void render_steps(std::span<const int> steps, const View& view, const FrameCallback& on_frame);

  // The two halves of render() across ranks, for a caller that must agree with the other ranks in
  // between (a failure on one rank must stop all before any waits in the compositing exchange).
  MultiDeviceFrame render_partials(const View& view);
  void composite(MultiDeviceFrame& partials, const View& view, Frame& frame);

  // Another transfer function. A static volume keeps its partition and resident bricks: each device's
  // tables and occupancy grids are rewritten, and only bricks it turns from empty to non-empty are
  // uploaded (MultiDeviceRenderer::set_transfer_function). A time-varying volume, or the time
  // partition, sets the devices up again (the old ones are released first).
  void set_transfer_function(const TransferFunction& transfer_function);
  // Stops the frame in progress at its next brick or upload (it throws Cancelled); the renderer stays
  // usable. Any thread. A cancel with no frame in progress applies to the next one.
  void cancel() { cancel_ = true; }

  // The bricks, devices and counts of what renders (partition, notes, uploads, dispatches).
  const MultiDeviceRenderer& devices() const { return *devices_; }
  const Volume& volume() const { return sequence_.description(); }
  int steps() const { return sequence_.steps(); }
  const TransferFunction& transfer_function() const { return *transfer_function_; }
  // The strategy chosen across ranks (after the first frame for auto), and what auto timed.
  const StrategySelector* strategy() const { return selector_.get(); }
  // The bound on what early termination changed in each channel, for `settings` (render_error.hpp).
  double ert_error_bound(const RenderSettings& settings) const;

 private:
  Renderer(const vk::Instance& instance, std::unique_ptr<VolumeSequence> owned, const VolumeSequence* sequence,
           const TransferFunction& transfer_function, std::optional<BrickPartition> partition,
           RendererOptions options);
  MultiDeviceOptions device_options() const;
  void build_devices();
  void hold_reach_of(const RenderSettings& settings);
  // Clipping: the devices hold the bricks of clip_; a view that clips otherwise makes them again.
  void hold_clip_of(const RenderSettings& settings);
  // Adaptive sampling: the global level grid on every device, built once (from step 0) at the first
  // render that asks for it.
  void hold_sample_levels_of(const RenderSettings& settings);
  void play(std::span<const int> steps, const View& view, const FrameCallback& on_frame);
  void composite_eye(MultiDeviceFrame& partials, const EyeView& eye, int index, const View& view,
                     Communicator* across, Image& into);

  const vk::Instance& instance_;
  std::unique_ptr<VolumeSequence> owned_sequence_;  // a static volume wrapped as one step
  const VolumeSequence& sequence_;
  std::unique_ptr<TransferFunction> transfer_function_;  // stable address: the devices refer to it
  std::optional<BrickPartition> given_partition_;
  RendererOptions options_;
  SampleReach reach_;
  Clipping clip_;  // what the devices were built for: the bricks it removes are not held
  bool sample_levels_set_ = false;
  std::atomic<bool> cancel_ = false;
  std::unique_ptr<MultiDeviceRenderer> devices_;
  struct Blender;  // the GPU compositor, on whichever device holds the final image
  std::unique_ptr<Blender> gpu_;
  std::unique_ptr<StrategySelector> selector_;  // across ranks
  Frame target_frame_;  // render_into's host frame, reused
  std::vector<std::unique_ptr<ImageDelivery>> deliveries_;  // one per target device
};

}  // namespace strata
