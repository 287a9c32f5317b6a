#include "strata/render/ray_caster.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <utility>

#include "strata/core/errors.hpp"
#include "strata/vk/gpu_resources.hpp"

namespace strata {
namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// A job with nothing to render: every rectangle empty in width or in height.
bool nothing_to_render(std::span<const Rect> footprints) {
  int most_width = 0, rows = 0;
  for (const Rect& f : footprints) most_width = std::max(most_width, f.width), rows += f.height;
  return most_width == 0 || rows == 0;
}

}  // namespace

RayCaster::RayCaster(vk::Device& device, const TransferFunction& transfer_function, RayCastProgram program,
                     VolumeStorage storage, VkDeviceSize staging_slot_bytes)
    : device_(device),
      tables_(device, transfer_function),
      pipelines_(device, program),
      storage_(device, transfer_function, storage, staging_slot_bytes),
      transfer_function_(transfer_function),
      bindings_(device, pipelines_.set_layout()),
      dispatch_(device, pipelines_.layout()) {
  upload_levels(SampleLevelGrid{glm::ivec3(1), {glm::vec2(0.0f)}});
}

void RayCaster::upload_levels(const SampleLevelGrid& grid) {
  levels_ = vk::Image(device_, {VK_IMAGE_TYPE_3D, VK_FORMAT_R32G32_SFLOAT,
                                {uint32_t(grid.cells.x), uint32_t(grid.cells.y), uint32_t(grid.cells.z)},
                                VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT});
  vk::upload_image(device_, levels_, std::as_bytes(std::span(grid.rates)));
  bindings_.write_sample_levels(tables_.sampler(), levels_.view());
}

void RayCaster::set_sample_levels(const SampleLevelGrid& grid) {
  dispatch_.wait_idle();  // the old image may still be read by the last frame
  upload_levels(grid);
  has_levels_ = true;
  level_cells_ = grid.cells;
}

void RayCaster::set_transfer_function(const TransferFunction& transfer_function, const SlotVoxels& step_of) {
  dispatch_.wait_idle();  // the tables and occupancy grids may still be read by the last frame
  transfer_function_ = transfer_function;
  tables_.set(transfer_function);
  bindings_.write_transfer_tables(tables_);
  storage_.set_transfer_function(transfer_function);
  for (int brick = 0; brick < storage_.size(); ++brick)
    for (int slot = 0; slot < int(storage_.brick(brick).slots.size()); ++slot)
      if (std::shared_ptr<const Volume> voxels = step_of(brick, slot)) storage_.reclassify(brick, slot, *voxels);
  has_levels_ = false;
}

void RayCaster::set_sample_levels(const Volume& volume) { set_sample_levels(sample_level_grid(volume, transfer_function_)); }

RayCaster::RayCaster(vk::Device& device, const Volume& volume, const TransferFunction& transfer_function,
                     RayCastProgram program, VolumeStorage storage)
    : RayCaster(device, transfer_function, program, storage) {
  add_brick(volume, whole_volume_region(volume));
}

int RayCaster::add_brick(const Volume& volume, const BrickRegion& region) {
  int handle = add_brick(volume, region, 1);
  upload(handle, 0, volume);
  warm_up(handle);
  return handle;
}

int RayCaster::add_brick(const Volume& volume, const BrickRegion& region, int slots) {
  int handle = storage_.add(volume, region, slots);
  bindings_.add_brick(handle, storage_.brick(handle), tables_, dispatch_.bindings());
  return handle;
}

void RayCaster::warm_up(int brick, int slot) { warm_up(brick, slot, RenderSettings{}); }

// Lavapipe compiles a pipeline's shader at its first dispatch: pay that here, in start-up, so frame
// timings measure rendering alone.
void RayCaster::warm_up(int brick, int slot, const RenderSettings& variant_settings) {
  const StoredBrick& stored = storage_.brick(brick);
  unsigned variant = PipelineCache::variant(!stored.whole(), variant_settings);
  if (warmed_up_[variant]) return;
  warmed_up_[variant] = true;
  const Volume& volume = stored.info;
  Camera camera;
  camera.eye = glm::dvec3(0.0, -2.0 * glm::length(volume.extent()), 0.0);
  RenderSettings settings = variant_settings;
  settings.step = glm::length(volume.extent()) / 4.0;
  int dispatches = dispatches_;
  CameraRays rays = camera_rays(camera, 1, 1);
  Rect pixel{0, 0, 1, 1};
  render_partials(brick, slot, std::span(&rays, 1), 1, 1, std::span(&pixel, 1), settings);
  dispatches_ = dispatches;
}

DispatchJob RayCaster::dispatch_job(const BrickJob& job, std::span<const CameraRays> eyes, int width, int height,
                                    const RenderSettings& settings) {
  const StoredBrick& brick = storage_.brick(job.brick);
  SlotState state = storage_.state(job.brick, job.slot);
  if (state.uploaded.value == 0) throw std::logic_error("RayCaster: rendering a slot that was never uploaded");
  Volume info = brick.info;
  info.value_range = state.value_range;
  DispatchJob d;
  d.pipeline = pipelines_.pipeline(PipelineCache::variant(!brick.whole(), settings));
  d.set = bindings_.set(job.brick, job.slot);
  d.params = make_ray_cast_params(info, brick.region, eyes, width, height, job.footprints, settings);
  d.params.transfer.x = float(tables_.point_texels() - 1);
  if (settings.max_level > 0 && glm::ivec3(glm::vec3(d.params.level_cells)) != level_cells_)
    throw std::invalid_argument("RayCaster: the sample-level grid is of another volume's macro cells");
  d.footprints = job.footprints;
  d.uploaded = state.uploaded;
  return d;
}

// The device waits for each brick's upload by itself; waiting here as well, once the renders are
// submitted, only measures how long they could not all start (an upload not done in time), which the
// residency benchmarks report. The points are of one timeline, so the latest covers them all.
double RayCaster::wait_for_uploads(std::span<const DispatchJob> jobs) const {
  vk::SyncPoint latest{0, vk::QueueRole::transfer};
  for (const DispatchJob& job : jobs) {
    if (job.uploaded.queue != latest.queue) throw std::logic_error("RayCaster: uploads on two timelines");
    latest.value = std::max(latest.value, job.uploaded.value);
  }
  auto start = std::chrono::steady_clock::now();
  device_.wait(latest);
  return elapsed_ms(start);
}

std::vector<std::vector<PartialImage>> RayCaster::render_bricks(std::span<const BrickJob> jobs,
                                                                std::span<const CameraRays> eyes, int width,
                                                                int height, const RenderSettings& settings,
                                                                FrameTimings* timings) {
  // Both change descriptors, which is allowed only while nothing submitted reads them: before this
  // frame's submission (the last frame was waited for).
  if (settings.preintegration && tables_.ensure_preintegration()) bindings_.write_preintegrated(tables_);
  if (settings.max_level > 0 && !has_levels_)
    throw InputError("render.max_level: this renderer has no sample-level grid (RayCaster::set_sample_levels)");
  for (const BrickJob& job : jobs) warm_up(job.brick, job.slot, settings);
  std::vector<std::vector<PartialImage>> partials(jobs.size());
  std::vector<BrickJob> rendered;
  std::vector<DispatchJob> dispatched;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    for (const Rect& f : jobs[i].footprints) partials[i].push_back({jobs[i].brick, f, {}});
    if (nothing_to_render(jobs[i].footprints)) continue;
    dispatched.push_back(dispatch_job(jobs[i], eyes, width, height, settings));
    rendered.push_back(jobs[i]);
  }
  FrameTimings t;
  if (!dispatched.empty()) {
    std::vector<DispatchResult> results = run(rendered, dispatched, t);
    for (std::size_t i = 0, d = 0; i < jobs.size(); ++i) {
      if (nothing_to_render(jobs[i].footprints)) continue;
      for (std::size_t eye = 0; eye < partials[i].size(); ++eye) partials[i][eye].pixels = std::move(results[d].pixels[eye]);
      t.samples += results[d++].samples;
    }
  }
  if (timings != nullptr) *timings = t;
  return partials;
}

// Submits the dispatches, each after its own upload, and waits once for them all.
std::vector<DispatchResult> RayCaster::run(std::span<const BrickJob> jobs, std::span<DispatchJob> dispatched,
                                           FrameTimings& timings) {
  if (dispatch_.reserve(dispatched)) bindings_.write_frame(dispatch_.bindings());
  for (std::size_t i = 0; i < dispatched.size(); ++i) take_ownership(jobs[i], dispatched[i]);
  auto start = std::chrono::steady_clock::now();
  vk::SyncPoint done = dispatch_.submit(dispatched);
  for (const BrickJob& job : jobs) storage_.mark_read(job.brick, job.slot, done);
  timings.upload_wait_ms = wait_for_uploads(dispatched);
  device_.wait(done);
  dispatches_ += int(dispatched.size());
  timings.render_ms = elapsed_ms(start);
  start = std::chrono::steady_clock::now();
  std::vector<DispatchResult> results = dispatch_.read_back(dispatched);
  timings.readback_ms = elapsed_ms(start);
  return results;
}

// An upload on another queue family ends with a release: the first render after it acquires.
void RayCaster::take_ownership(const BrickJob& job, DispatchJob& dispatched) {
  if (!storage_.take_acquire(job.brick, job.slot)) return;
  const StoredSlot& slot = storage_.brick(job.brick).slots.at(std::size_t(job.slot));
  dispatched.acquire = {slot.image.get(), slot.occupancy.get()};
}

std::vector<PartialImage> RayCaster::render_partials(int brick, std::span<const CameraRays> eyes, int width,
                                                     int height, std::span<const Rect> footprints,
                                                     const RenderSettings& settings, FrameTimings* timings) {
  return render_partials(brick, 0, eyes, width, height, footprints, settings, timings);
}

std::vector<PartialImage> RayCaster::render_partials(int brick, int slot, std::span<const CameraRays> eyes,
                                                     int width, int height, std::span<const Rect> footprints,
                                                     const RenderSettings& settings, FrameTimings* timings) {
  BrickJob job{brick, slot, footprints};
  return std::move(render_bricks(std::span(&job, 1), eyes, width, height, settings, timings).front());
}

PartialImage RayCaster::render_partial(int brick, const CameraRays& rays, int width, int height, Rect footprint,
                                       const RenderSettings& settings, FrameTimings* timings) {
  return std::move(render_partials(brick, std::span(&rays, 1), width, height, std::span(&footprint, 1), settings,
                                   timings)
                       .front());
}

Image RayCaster::render(const CameraRays& rays, int width, int height, const RenderSettings& settings,
                        FrameTimings* timings) {
  PartialImage partial = render_partial(0, rays, width, height, Rect{0, 0, width, height}, settings, timings);
  Image image(width, height);
  image.pixels = std::move(partial.pixels);
  return image;
}

}  // namespace strata
