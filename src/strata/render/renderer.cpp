#include "strata/render/renderer.hpp"

#include <algorithm>
#include <chrono>

#include "strata/composite/brick_tint.hpp"
#include "strata/composite/composite.hpp"
#include "strata/composite/counting_communicator.hpp"
#include "strata/core/errors.hpp"
#include "strata/core/render_error.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/sample_levels.hpp"
#include "strata/partition/screen_footprint.hpp"
#include "strata/partition/visibility_order.hpp"
#include "strata/render/gpu_compositor.hpp"

namespace strata {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::vector<CameraRays> rays_of(const std::vector<EyeView>& eyes) {
  std::vector<CameraRays> rays;
  for (const EyeView& eye : eyes) rays.push_back(eye.rays);
  return rays;
}

std::vector<PartialImage>& partials_of(MultiDeviceFrame& frame, int eye) {
  return eye == 0 ? frame.partials : frame.second_eye_partials;
}

// The same on every rank: from the partition and the camera, never from pixels, so every rank
// agrees on who takes part without a message.
CompositeOrder composite_order(const MultiDeviceRenderer& devices, const MultiDeviceOptions& options,
                               const Volume& volume, const EyeView& eye, const View& view) {
  const BrickPartition& partition = devices.partition();
  CompositeOrder order;
  order.front_to_back_bricks = visibility_order(partition, volume, eye.camera);
  const int per_rank = rank_bricks(options, 0).second;
  // The partition's emptiness is the same on every rank, but final only for a static volume whose
  // settings read no further than the trilinear cell; otherwise a brick's owner alone knows, so it
  // takes part (with an empty partial if it has nothing).
  const bool emptiness_known = devices.steps() == 1 && options.reach.values <= 1;
  for (const Brick& brick : partition.bricks()) {
    order.brick_rank.push_back(brick.id / per_rank);
    auto [lo, hi] = partition.world_bounds(brick.id, volume);
    order.brick_active.push_back(!(emptiness_known && brick.empty) && !devices.brick_clipped(brick.id) &&
                                 !screen_footprint(eye.rays, view.width, view.height, lo, hi).empty());
  }
  return order;
}

// This rank's partials, moved out of a frame's (indexed by brick id).
std::vector<PartialImage> own_partials(std::vector<PartialImage>& partials, const MultiDeviceOptions& options) {
  auto [first, last] = rank_bricks(options, options.rank);
  std::vector<PartialImage> local;
  for (int id = first; id < last; ++id) local.push_back(std::move(partials[std::size_t(id)]));
  return local;
}

void copy_stats(const MultiDeviceFrame& partials, Frame& frame) {
  frame.step = partials.step;
  frame.stats.render_ms = partials.render_ms;
  frame.stats.readback_ms = partials.readback_ms;
  frame.stats.upload_wait_ms = partials.upload_wait_ms;
  frame.stats.uploaded_bytes = partials.uploaded_bytes;
  frame.stats.samples = partials.samples;
  frame.stats.events = partials.events;
}

}  // namespace

// The GPU compositor follows the final image's device: when that device is dropped, the survivor
// that took its place composites (the old compositor is destroyed while its device still exists).
struct Renderer::Blender {
  std::optional<GpuCompositor> compositor;
  GpuCompositor& on(vk::Device& device) {
    if (!compositor || &compositor->device() != &device) compositor.emplace(device);
    return *compositor;
  }
};

Renderer::Renderer(const vk::Instance& instance, const Volume& volume, const TransferFunction& transfer_function,
                   RendererOptions options)
    : Renderer(instance, std::make_unique<VolumeSequence>(volume), nullptr, transfer_function, std::nullopt, options) {}

Renderer::Renderer(const vk::Instance& instance, const VolumeSequence& sequence,
                   const TransferFunction& transfer_function, RendererOptions options)
    : Renderer(instance, nullptr, &sequence, transfer_function, std::nullopt, options) {}

Renderer::Renderer(const vk::Instance& instance, const Volume& volume, const TransferFunction& transfer_function,
                   BrickPartition partition, RendererOptions options)
    : Renderer(instance, std::make_unique<VolumeSequence>(volume), nullptr, transfer_function, std::move(partition),
               options) {}

Renderer::Renderer(const vk::Instance& instance, std::unique_ptr<VolumeSequence> owned, const VolumeSequence* sequence,
                   const TransferFunction& transfer_function, std::optional<BrickPartition> partition,
                   RendererOptions options)
    : instance_(instance),
      owned_sequence_(std::move(owned)),
      sequence_(owned_sequence_ ? *owned_sequence_ : *sequence),
      transfer_function_(std::make_unique<TransferFunction>(transfer_function)),
      given_partition_(std::move(partition)),
      options_(std::move(options)),
      reach_(sample_reach(options_.settings, sequence_.description().spacing)),
      clip_(options_.settings.clip),
      gpu_(std::make_unique<Blender>()) {
  if (options_.communicator) selector_ = std::make_unique<StrategySelector>(options_.strategy);
  build_devices();
}

Renderer::~Renderer() = default;

MultiDeviceOptions multi_device_options(const RendererOptions& options) {
  MultiDeviceOptions devices{options.devices, options.bricks_per_device, options.fault};
  if (!options.adopted_devices.empty()) {
    devices.devices = std::max(options.devices, int(options.adopted_devices.size()));
    devices.adopted_devices = options.adopted_devices;
  }
  if (options.communicator) {
    devices.rank = options.communicator->rank();
    devices.ranks = options.communicator->size();
  }
  devices.residency = options.residency;
  devices.prefetch = options.prefetch;
  devices.partition = options.partition;
  devices.device_memory = options.device_memory;
  return devices;
}

MultiDeviceOptions Renderer::device_options() const {
  MultiDeviceOptions devices = multi_device_options(options_);
  devices.reach = reach_;
  devices.clip = clip_;
  devices.cancel = &cancel_;
  if (options_.progress)
    devices.on_upload = [progress = options_.progress](int done, int total) { progress({"upload", done, total}); };
  return devices;
}

void Renderer::build_devices() {
  sample_levels_set_ = false;
  gpu_->compositor.reset();
  devices_.reset();  // the old devices go before the new ones are made: half the memory at the peak
  const MultiDeviceOptions options = device_options();
  if (given_partition_)
    devices_ = std::make_unique<MultiDeviceRenderer>(instance_, *sequence_.load(0), *transfer_function_,
                                                     *given_partition_, options);
  else
    devices_ = std::make_unique<MultiDeviceRenderer>(instance_, sequence_, *transfer_function_, options);
}

void Renderer::set_transfer_function(const TransferFunction& transfer_function) {
  *transfer_function_ = transfer_function;
  sample_levels_set_ = false;  // the level grid was judged against the old function
  if (devices_->set_transfer_function(*transfer_function_)) return;
  devices_.reset();
  build_devices();
}

// A longer pre-integrated step, or a wider filter, reads further past each brick: hold more ghost
// layers. A volume that holds only this rank's box cannot grow its ghosts (MultiDeviceRenderer throws).
void Renderer::hold_reach_of(const RenderSettings& settings) {
  const SampleReach needed = sample_reach(settings, sequence_.description().spacing);
  if (needed.values <= reach_.values && needed.ghosts <= reach_.ghosts) return;
  reach_ = {std::max(needed.values, reach_.values), std::max(needed.ghosts, reach_.ghosts)};
  build_devices();
}

// A view that clips otherwise than the devices were built for may need bricks they do not hold: the
// devices judge their bricks again for its clipping, and upload only those it shows again.
void Renderer::hold_clip_of(const RenderSettings& settings) {
  if (!clip_.active() || settings.clip == clip_) return;
  clip_ = settings.clip;
  if (!devices_->set_clip(clip_)) build_devices();
}

// One grid serves every time step: step 0's (docs/optics.md, "Adaptive sampling").
void Renderer::hold_sample_levels_of(const RenderSettings& settings) {
  if (settings.max_level <= 0 || sample_levels_set_) return;
  devices_->set_sample_levels(sample_level_grid(*sequence_.load(0), *transfer_function_));
  sample_levels_set_ = true;
}

double Renderer::ert_error_bound(const RenderSettings& settings) const {
  return strata::ert_error_bound(*transfer_function_, settings.ert_transmittance,
                                 int(devices_->partition().bricks().size()));
}

MultiDeviceFrame Renderer::render_partials(const View& view) {
  try {
    if (cancel_) throw Cancelled();
    hold_reach_of(view.settings);
    hold_clip_of(view.settings);
    hold_sample_levels_of(view.settings);
    return devices_->render_step(view.step, rays_of(eye_views(view)), view.width, view.height, view.settings);
  } catch (const Cancelled&) {
    cancel_ = false;  // said once: the next frame renders
    throw;
  }
}

void Renderer::composite_eye(MultiDeviceFrame& partials, const EyeView& eye, int index, const View& view,
                             Communicator* across, Image& into) {
  std::vector<PartialImage>& bricks = partials_of(partials, index);
  if (across) {
    const MultiDeviceOptions options = device_options();
    selector_->composite(*across, own_partials(bricks, options),
                         composite_order(*devices_, options, sequence_.description(), eye, view), view.width,
                         view.height, into);
    return;
  }
  std::vector<const PartialImage*> ordered;
  for (int brick : visibility_order(devices_->partition(), sequence_.description(), eye.camera))
    ordered.push_back(&bricks[std::size_t(brick)]);
  if (options_.blend == Blend::gpu)
    into = gpu_->on(devices_->final_image_device()).composite(ordered, view.width, view.height);
  else
    composite_front_to_back(ordered, into, view.width, view.height);
}

void Renderer::composite(MultiDeviceFrame& partials, const View& view, Frame& frame) {
  auto start = std::chrono::steady_clock::now();
  const std::vector<EyeView> eyes = eye_views(view);
  frame.eyes.resize(eyes.size());
  copy_stats(partials, frame);
  // --debug bricks: before the partial files are kept, so that they composite to the tinted image.
  if (options_.tint_bricks)
    for (std::size_t e = 0; e < eyes.size(); ++e)
      for (PartialImage& partial : partials_of(partials, int(e))) tint_partial(partial, brick_colour(partial.brick));
  if (options_.keep_partials) frame.partials = {partials.partials, partials.second_eye_partials};
  frame.partials.resize(options_.keep_partials ? eyes.size() : 0);
  // Across ranks with bricks split among them; a time partition's frames are each one rank's.
  std::optional<CountingCommunicator> across;
  if (selector_ && options_.partition == Partition::bricks) across.emplace(*options_.communicator);
  // Each eye into last frame's image: a fresh one would fault its pages in again.
  for (std::size_t e = 0; e < eyes.size(); ++e)
    composite_eye(partials, eyes[e], int(e), view, across ? &*across : nullptr, frame.eyes[e]);
  frame.stats.bytes_sent = across ? across->bytes_sent() : 0;
  frame.stats.composite_ms = ms_since(start);
}

Frame Renderer::render(const View& view) {
  Frame frame;
  render(view, frame);
  return frame;
}

void Renderer::render(const View& view, Frame& frame) {
  MultiDeviceFrame partials = render_partials(view);
  composite(partials, view, frame);
}

FrameStats Renderer::render_into(const View& view, const ImageTarget& target) {
  check_target(target, int(eye_views(view).size()));
  render(view, target_frame_);
  auto same_device = [&](const auto& delivery) { return &delivery->device() == target.device; };
  auto delivery = std::find_if(deliveries_.begin(), deliveries_.end(), same_device);
  if (delivery == deliveries_.end())
    delivery = deliveries_.insert(deliveries_.end(), std::make_unique<ImageDelivery>(*target.device));
  (*delivery)->deliver(target_frame_.eyes.at(std::size_t(target.eye)), target);
  return target_frame_.stats;
}

void Renderer::render_steps(std::span<const int> steps, const View& view, const FrameCallback& on_frame) {
  try {
    if (cancel_) throw Cancelled();
    hold_reach_of(view.settings);
    hold_clip_of(view.settings);
    hold_sample_levels_of(view.settings);
    play(steps, view, on_frame);
  } catch (const Cancelled&) {
    cancel_ = false;
    throw;
  }
}

void Renderer::play(std::span<const int> steps, const View& view, const FrameCallback& on_frame) {
  Frame frame;
  int done = 0;
  devices_->render_steps(steps, rays_of(eye_views(view)), view.width, view.height, view.settings,
                         [&](std::size_t index, MultiDeviceFrame&& partials) {
                           View shown = view;
                           shown.step = partials.step;
                           frame.index = int(index);
                           composite(partials, shown, frame);
                           on_frame(frame);
                           if (options_.progress) options_.progress({"frame", ++done, int(steps.size())});
                         });
}

}  // namespace strata
