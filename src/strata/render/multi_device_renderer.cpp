#include "strata/render/multi_device_renderer.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "strata/core/errors.hpp"
#include "strata/render/brick_assignment.hpp"
#include "strata/render/brick_layout.hpp"
#include "strata/render/brick_storage.hpp"
#include "strata/render/brick_texels.hpp"
#include "strata/render/device_pool.hpp"
#include "strata/render/schedulers.hpp"
#include "strata/render/upload_progress.hpp"

namespace strata {

std::pair<int, int> rank_bricks(const MultiDeviceOptions& options, int rank) {
  const int per_rank = options.devices * options.bricks_per_device;
  return {rank * per_rank, (rank + 1) * per_rank};
}

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume,
                                         const TransferFunction& transfer_function, MultiDeviceOptions options)
    : MultiDeviceRenderer(instance, std::make_unique<VolumeSequence>(volume), nullptr, transfer_function, std::nullopt,
                          std::move(options)) {}

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume,
                                         const TransferFunction& transfer_function, BrickPartition partition,
                                         MultiDeviceOptions options)
    : MultiDeviceRenderer(instance, std::make_unique<VolumeSequence>(volume), nullptr, transfer_function,
                          std::move(partition), std::move(options)) {}

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const VolumeSequence& sequence,
                                         const TransferFunction& transfer_function, MultiDeviceOptions options)
    : MultiDeviceRenderer(instance, nullptr, &sequence, transfer_function, std::nullopt, std::move(options)) {}

namespace {

BrickPartition build_partition(const VolumeSequence& sequence, const TransferFunction& tf,
                               const MultiDeviceOptions& options) {
  if (options.partition == Partition::bricks)
    check_brick_count(sequence.description().dims, options.ranks, options.devices, options.bricks_per_device);
  std::shared_ptr<const Volume> first = sequence.load(0);
  if (options.partition == Partition::time) return BrickPartition::build(*first, tf, 1);
  return BrickPartition::build(*first, tf, options.ranks * options.devices * options.bricks_per_device,
                               options.devices * options.bricks_per_device);
}

void check_options(const MultiDeviceOptions& options, int bricks) {
  const int expected =
      options.partition == Partition::time ? 1 : options.ranks * options.devices * options.bricks_per_device;
  if (bricks != expected)
    throw std::invalid_argument("MultiDeviceRenderer: the partition has " + std::to_string(bricks) +
                                " bricks, not ranks * devices * bricks_per_device");
  if (options.fault)
    for (int device : options.fault->devices)
      if (device >= options.devices)
        throw InputError("STRATA_FAULT: device " + std::to_string(device) + " does not exist: this rank has " +
                         std::to_string(options.devices) + " device(s), 0 to " + std::to_string(options.devices - 1));
  if (options.rank < 0 || options.rank >= options.ranks)
    throw std::invalid_argument("MultiDeviceRenderer: rank " + std::to_string(options.rank) + " of " +
                                std::to_string(options.ranks));
}

// The steps device `device` renders: all of them, or (--partition time) its range.
StepRange steps_of(int device, int steps, const MultiDeviceOptions& options) {
  if (options.partition == Partition::bricks) return {0, steps};
  auto [first, last] = time_partition_range(steps, options.rank, options.ranks, device, options.devices);
  return {first, last};
}

// The bricks each device will hold: its share of the rank's, or (--partition time) the one brick
// when it has steps to render.
std::vector<std::vector<int>> bricks_by_device(const MultiDeviceOptions& options, int steps) {
  if (options.partition == Partition::bricks) return assign_bricks(rank_bricks(options, options.rank), options.devices);
  std::vector<std::vector<int>> bricks(std::size_t(options.devices));
  for (int d = 0; d < options.devices; ++d)
    if (steps_of(d, steps, options).count() > 0) bricks[std::size_t(d)].push_back(0);
  return bricks;
}

// The slots per brick, the same on every device: sized for the device holding the most (empty bricks
// counted: a later step may fill them), each slot at what its device's driver will allocate for it
// (padding included), so that the ledger's peak stays within the budget the plan was made for. Before
// the slots, the largest brick alone: when it cannot fit, no residency could.
ResidencyPlan plan_slots(const BrickLayout& layout, int steps, const MultiDeviceOptions& options,
                         const DevicePool& pool, std::uint64_t budget) {
  std::uint64_t most_bytes = 0, largest_brick = 0;
  int most_device = 0, most_steps = 1;
  std::vector<std::vector<int>> bricks = bricks_by_device(options, steps);
  for (int d = 0; d < options.devices; ++d) {
    std::uint64_t bytes = 0;
    for (int id : bricks[std::size_t(d)]) {
      const BrickRegion region = layout.region(id);
      const vk::ImageCreateInfo slot =
          slot_image_info(layout.volume().type, region.resident_hi - region.resident_lo, VolumeStorage::filter_exact);
      const std::uint64_t brick = vk::image_memory_bytes(pool.device(d), slot);
      largest_brick = std::max(largest_brick, brick);
      bytes += brick;
    }
    if (bytes > most_bytes) most_bytes = bytes, most_device = d;
    most_steps = std::max(most_steps, steps_of(d, steps, options).count());
  }
  check_brick_fits(largest_brick, most_bytes, budget, most_device);
  Residency mode = steps == 1 ? Residency::cache : options.residency;
  return plan_residency(mode, options.prefetch, most_steps, most_bytes, budget, most_device);
}

}  // namespace

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, std::unique_ptr<VolumeSequence> owned,
                                         const VolumeSequence* sequence, const TransferFunction& transfer_function,
                                         std::optional<BrickPartition> partition, MultiDeviceOptions options)
    : owned_sequence_(std::move(owned)),
      sequence_(owned_sequence_ ? *owned_sequence_ : *sequence),
      partition_mode_(options.partition),
      progress_(std::make_unique<UploadProgress>(options.on_upload)) {
  BrickPartition bricks = partition ? std::move(*partition) : build_partition(sequence_, transfer_function, options);
  check_options(options, int(bricks.bricks().size()));
  judged_ = options.partition == Partition::bricks ? rank_bricks(options, options.rank) : std::pair(0, 0);
  layout_ = std::make_unique<BrickLayout>(sequence_, transfer_function, std::move(bricks), options.reach, judged_,
                                          options.clip);
  pool_ = std::make_unique<DevicePool>(instance, options.devices, options.fault, options.adopted_devices);
  budget_ = options.device_memory ? *options.device_memory : pool_->device(0).device_local_bytes();
  plan_ = plan_slots(*layout_, sequence_.steps(), options, *pool_, budget_);
  if (!plan_.note.empty() && sequence_.steps() > 1) notes_.push_back(plan_.note);
  create_lanes(transfer_function, options);
  assign_initial_bricks(options);
  fill_initial_slots();
}

MultiDeviceRenderer::~MultiDeviceRenderer() = default;

void MultiDeviceRenderer::create_lanes(const TransferFunction& transfer_function, const MultiDeviceOptions& options) {
  for (int d = 0; d < options.devices; ++d) {
    DeviceLaneCreateInfo info;
    info.transfer_function = &transfer_function;
    info.staging_slot_bytes = options.staging_slot_bytes;
    info.ring = {&sequence_, layout_.get(), steps_of(d, sequence_.steps(), options), plan_.slots,
                 plan_.mode == Residency::async ? plan_.slots - 1 : 0, options.cancel, progress_.get()};
    pool_->set_lane(d, std::make_unique<DeviceLane>(d, pool_->device(d), info));
  }
}

// Empty bricks of a static volume are never assigned: neither uploaded nor dispatched.
void MultiDeviceRenderer::assign_initial_bricks(const MultiDeviceOptions& options) {
  std::vector<std::vector<int>> bricks = bricks_by_device(options, sequence_.steps());
  owner_.assign(std::size_t(layout_->size()), -1);
  for (int d = 0; d < options.devices; ++d)
    for (int id : bricks[std::size_t(d)]) {
      owner_[std::size_t(id)] = d;
      if (!layout_->empty(id)) pool_->lane(d)->add_brick(id);
    }
}

bool MultiDeviceRenderer::set_transfer_function(const TransferFunction& transfer_function) {
  if (sequence_.steps() > 1 || partition_mode_ != Partition::bricks) return false;
  const std::shared_ptr<const Volume> volume = sequence_.load(0);
  if (volume->held_dims() != volume->dims) return false;  // a rank's share: its bricks were judged elsewhere
  const std::vector<int> alive = pool_->alive_devices();
  if (alive.empty()) throw std::runtime_error("no device is left");
  for (int d : alive) pool_->lane(d)->wait_for_uploads();  // the uploaders read the layout
  const std::vector<int> filled = layout_->set_transfer_function(transfer_function, *volume, judged_);
  for (int d : alive) pool_->lane(d)->set_transfer_function(transfer_function);
  hold_shown_bricks(filled);
  return true;
}

bool MultiDeviceRenderer::set_clip(const Clipping& clip) {
  if (partition_mode_ != Partition::bricks) return false;
  const std::vector<int> alive = pool_->alive_devices();
  if (alive.empty()) throw std::runtime_error("no device is left");
  for (int d : alive) pool_->lane(d)->wait_for_uploads();  // the uploaders read the layout
  const std::vector<int> shown = layout_->set_clip(clip);
  for (int d : alive) pool_->lane(d)->judge_again();
  hold_shown_bricks(shown);
  return true;
}

void MultiDeviceRenderer::hold_shown_bricks(const std::vector<int>& shown) {
  const std::vector<int> alive = pool_->alive_devices();
  std::vector<int> held;  // a brick once shown and hidden again keeps its slots
  for (int d : alive)
    for (int id : pool_->lane(d)->bricks()) held.push_back(id);
  std::vector<int> receivers;
  for (int id : shown) {
    if (std::find(held.begin(), held.end(), id) != held.end()) continue;
    const int owner = owner_[std::size_t(id)];
    if (owner < 0) continue;  // another rank's brick
    const int device = std::find(alive.begin(), alive.end(), owner) != alive.end() ? owner : alive.front();
    pool_->lane(device)->add_brick(id);
    if (std::find(receivers.begin(), receivers.end(), device) == receivers.end()) receivers.push_back(device);
  }
  if (sequence_.steps() == 1)
    for (int d : receivers) pool_->lane(d)->upload_missing(0);
}

// Start-up uploads, counted ahead so that on_upload's first report has the whole total.
void MultiDeviceRenderer::fill_initial_slots() {
  int uploads = 0;
  for (int d = 0; d < pool_->size(); ++d) {
    const DeviceLane& lane = *pool_->lane(d);
    uploads += int(lane.bricks().size()) * std::min(plan_.slots, lane.steps().count());
  }
  progress_->expect(uploads);
  for (int d = 0; d < pool_->size(); ++d) pool_->lane(d)->fill_initial_slots();
  progress_->settle();
}

const BrickPartition& MultiDeviceRenderer::partition() const { return layout_->partition(); }

bool MultiDeviceRenderer::brick_empty(int brick) const { return layout_->empty(brick); }

bool MultiDeviceRenderer::brick_clipped(int brick) const { return layout_->clipped(brick); }

int MultiDeviceRenderer::empty_bricks() const {
  int empty = 0;
  for (int id = 0; id < layout_->size(); ++id) empty += layout_->empty(id);
  return empty;
}

int MultiDeviceRenderer::devices_alive() const { return int(pool_->alive_devices().size()); }

int MultiDeviceRenderer::devices_lost() const { return pool_->size() - devices_alive(); }

void MultiDeviceRenderer::set_sample_levels(const SampleLevelGrid& grid) {
  for (int d = 0; d < pool_->size(); ++d)
    if (DeviceLane* lane = pool_->lane(d)) lane->caster().set_sample_levels(grid);
}

int MultiDeviceRenderer::uploads() const {
  int n = 0;
  for (int d = 0; d < pool_->size(); ++d) n += pool_->lane(d) ? pool_->lane(d)->caster().uploads() : 0;
  return n;
}

int MultiDeviceRenderer::dispatches() const {
  int n = 0;
  for (int d = 0; d < pool_->size(); ++d) n += pool_->lane(d) ? pool_->lane(d)->caster().dispatches() : 0;
  return n;
}

std::string MultiDeviceRenderer::device_name() const {
  std::vector<int> alive = pool_->alive_devices();
  return alive.empty() ? "none" : pool_->device(alive.front()).name();
}

vk::Device& MultiDeviceRenderer::final_image_device() const {
  std::vector<int> alive = pool_->alive_devices();
  if (alive.empty()) throw std::runtime_error("no device is left");
  return pool_->device(alive.front());
}

std::vector<vk::MemoryCounts> MultiDeviceRenderer::device_memory() const {
  std::vector<vk::MemoryCounts> counts;
  for (int d = 0; d < pool_->size(); ++d) counts.push_back(pool_->device(d).memory_counts());
  return counts;
}

std::vector<std::string> MultiDeviceRenderer::transfer_queue_descriptions() const {
  std::vector<std::string> lines;
  for (int d : pool_->alive_devices()) {
    const vk::QueueChoice& q = pool_->device(d).queues();
    lines.push_back("device " + std::to_string(d) + ": uploads on " + vk::to_string(q.kind) + " (family " +
                    std::to_string(q.transfer_family) + ", queue " + std::to_string(q.transfer_index) +
                    "; compute family " + std::to_string(q.compute_family) + ")");
  }
  return lines;
}

MultiDeviceFrame MultiDeviceRenderer::render(const CameraRays& rays, int width, int height,
                                             const RenderSettings& settings) {
  return render_step(0, std::span(&rays, 1), width, height, settings);
}

MultiDeviceFrame MultiDeviceRenderer::render(std::span<const CameraRays> eyes, int width, int height,
                                             const RenderSettings& settings) {
  return render_step(0, eyes, width, height, settings);
}

MultiDeviceFrame MultiDeviceRenderer::render_step(int step, std::span<const CameraRays> eyes, int width, int height,
                                                  const RenderSettings& settings) {
  return std::move(render_steps(std::span(&step, 1), eyes, width, height, settings).front());
}

std::vector<MultiDeviceFrame> MultiDeviceRenderer::render_steps(std::span<const int> steps,
                                                                std::span<const CameraRays> eyes, int width,
                                                                int height, const RenderSettings& settings) {
  std::vector<MultiDeviceFrame> frames(steps.size());
  render_steps(steps, eyes, width, height, settings,
               [&](std::size_t index, MultiDeviceFrame&& frame) { frames[index] = std::move(frame); });
  return frames;
}

void MultiDeviceRenderer::check_request(std::span<const int> steps, const RenderSettings& settings) const {
  const SampleReach needed = sample_reach(settings, layout_->volume().spacing);
  const SampleReach built = layout_->reach();
  if (needed.values > built.values || needed.ghosts > built.ghosts)
    throw std::invalid_argument("MultiDeviceRenderer: these render settings read " + std::to_string(needed.ghosts) +
                                " voxels past a brick, but it was built for " + std::to_string(built.ghosts) +
                                " (MultiDeviceOptions::reach)");
  if (layout_->clip().active() && settings.clip != layout_->clip())
    throw std::invalid_argument("MultiDeviceRenderer: these render settings clip otherwise than the renderer was "
                                "built for (MultiDeviceOptions::clip): its clipped-away bricks are not held");
  for (int step : steps)
    if (step < 0 || step >= sequence_.steps())
      throw std::out_of_range("MultiDeviceRenderer: step " + std::to_string(step) + " of " +
                              std::to_string(sequence_.steps()));
}

void MultiDeviceRenderer::render_steps(std::span<const int> steps, std::span<const CameraRays> eyes, int width,
                                       int height, const RenderSettings& settings, const FrameCallback& on_frame) {
  check_request(steps, settings);
  const FrameRequest request{eyes, width, height, settings};
  if (partition_mode_ == Partition::time) {
    render_time_ranges(*pool_, steps, request, on_frame);
    return;
  }
  for (std::size_t i = 0; i < steps.size(); ++i) on_frame(i, render_bricks_of_step(*pool_, *layout_, steps[i], request));
}

}  // namespace strata
