#include "strata/render/multi_device_renderer.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <stdexcept>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "strata/partition/brick_emptiness.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/screen_footprint.hpp"
#include "strata/render/ray_caster.hpp"
#include "strata/vk/vk_check.hpp"

namespace strata {

struct MultiDeviceRenderer::Worker {
  int index = 0;
  std::unique_ptr<vk::Device> device;
  std::unique_ptr<RayCaster> caster;
  std::map<int, int> bricks;  // partition brick id -> the caster's handle
  bool alive = true;
  std::optional<FaultKind> fault;
  std::string failure;
  int first_step = 0, last_step = 0;  // the steps it renders, [first, last)
  // Per brick id and slot: the step resident there (-1: none) and whether it was empty (not uploaded).
  struct Resident {
    int step = -1;
    bool empty = false;
  };
  std::mutex resident_mutex;  // between the uploader thread and the render thread
  std::map<int, std::vector<Resident>> resident;
  std::jthread uploader;  // async: uploads the next steps while this one renders
  std::exception_ptr upload_failure;
  uint64_t uploaded_reported = 0;  // bytes of the caster's uploads already counted in a frame
  ~Worker() {
    if (uploader.joinable()) uploader.join();  // before the caster it uploads through goes
  }
};

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume,
                                         const TransferFunction& transfer_function, MultiDeviceOptions options)
    : MultiDeviceRenderer(instance, std::make_unique<VolumeSequence>(volume), nullptr, transfer_function, std::nullopt,
                          options) {}

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume,
                                         const TransferFunction& transfer_function, BrickPartition partition,
                                         MultiDeviceOptions options)
    : MultiDeviceRenderer(instance, std::make_unique<VolumeSequence>(volume), nullptr, transfer_function,
                          std::move(partition), options) {}

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const VolumeSequence& sequence,
                                         const TransferFunction& transfer_function, MultiDeviceOptions options)
    : MultiDeviceRenderer(instance, nullptr, &sequence, transfer_function, std::nullopt, options) {}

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

}  // namespace

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, std::unique_ptr<VolumeSequence> owned,
                                         const VolumeSequence* sequence, const TransferFunction& transfer_function,
                                         std::optional<BrickPartition> partition, MultiDeviceOptions options)
    : owned_sequence_(std::move(owned)),
      sequence_(owned_sequence_ ? *owned_sequence_ : *sequence),
      volume_(sequence_.description()),
      transfer_function_(transfer_function),
      transparency_(transfer_function),
      reach_(options.reach),
      partition_(partition ? std::move(*partition) : build_partition(sequence_, transfer_function, options)),
      partition_mode_(options.partition),
      fault_(options.fault) {
  const int expected = options.partition == Partition::time ? 1 : options.ranks * options.devices * options.bricks_per_device;
  if (partition_.bricks().size() != std::size_t(expected))
    throw std::invalid_argument("MultiDeviceRenderer: the partition has " + std::to_string(partition_.bricks().size()) +
                                " bricks, not ranks * devices * bricks_per_device");
  if (fault_)
    for (int device : fault_->devices)
      if (device >= options.devices)
        throw InputError("STRATA_FAULT: device " + std::to_string(device) + " does not exist: this rank has " +
                         std::to_string(options.devices) + " device(s), 0 to " + std::to_string(options.devices - 1));
  if (options.rank < 0 || options.rank >= options.ranks)
    throw std::invalid_argument("MultiDeviceRenderer: rank " + std::to_string(options.rank) + " of " +
                                std::to_string(options.ranks));
  for (int i = 0; i < options.devices; ++i) {
    auto worker = std::make_unique<Worker>();
    worker->index = i;
    worker->device = std::make_unique<vk::Device>(instance, std::size_t(i));  // round-robin over GPUs
    worker->caster = std::make_unique<RayCaster>(*worker->device, transfer_function, RayCastProgram::emission_absorption,
                                                 VolumeStorage::filter_exact, options.staging_slot_bytes);
    if (fault_ && std::find(fault_->devices.begin(), fault_->devices.end(), i) != fault_->devices.end())
      worker->fault = fault_->kind;
    if (options.partition == Partition::time) {
      std::tie(worker->first_step, worker->last_step) =
          time_partition_range(sequence_.steps(), options.rank, options.ranks, i, options.devices);
    } else {
      worker->last_step = sequence_.steps();
    }
    workers_.push_back(std::move(worker));
  }
  plan_slots(options);
  if (options.partition == Partition::time) {
    for (auto& worker : workers_)
      if (worker->last_step > worker->first_step) assign(0, *worker);
  } else {
    // Consecutive bricks of the kd-tree (depth-first order) go to the same device: spatial neighbours
    // share a device, so its partials could be composited locally before the global exchange.
    judge_static_emptiness(options);
    auto [first, last] = rank_bricks(options, options.rank);
    for (int id = first; id < last; ++id)
      if (!brick_empty(id)) assign(id, *workers_[std::size_t((id - first) * options.devices / (last - first))]);
  }
  fill_initial_slots();
}

// A static volume's bricks are judged once. The partition's judgement is exact for samples that read
// the trilinear cell past a face; settings that read further (cubic, pre-integration) are judged
// again on the values within their reach, which can only turn empty bricks into non-empty ones.
void MultiDeviceRenderer::judge_static_emptiness(const MultiDeviceOptions& options) {
  for (const Brick& brick : partition_.bricks()) empty_.push_back(brick.empty);
  if (sequence_.steps() > 1 || reach_.values <= 1) return;
  std::shared_ptr<const Volume> volume = sequence_.load(0);
  auto [first, last] = rank_bricks(options, options.rank);
  for (int id = first; id < last; ++id) {
    const Brick& brick = partition_.bricks()[std::size_t(id)];
    if (brick.empty)
      empty_[std::size_t(id)] =
          step_brick_empty(*volume, transparency_, brick_region(volume_, brick.lo, brick.hi, reach_.values));
  }
}

bool MultiDeviceRenderer::brick_empty(int brick_id) const {
  return sequence_.steps() == 1 && empty_.at(std::size_t(brick_id));
}

// The slots per brick, the same on every device: sized for the device holding the most.
void MultiDeviceRenderer::plan_slots(const MultiDeviceOptions& options) {
  std::uint64_t most_bytes = 0;
  int most_device = 0, most_steps = 1;
  auto [first, last] = rank_bricks(options, options.rank);
  for (const auto& worker : workers_) {
    std::uint64_t bytes = 0;
    for (int id = 0; id < int(partition_.bricks().size()); ++id) {
      bool mine = options.partition == Partition::time
                      ? worker->last_step > worker->first_step
                      : id >= first && id < last &&
                            (id - first) * options.devices / (last - first) == worker->index;
      if (!mine) continue;
      const Brick& brick = partition_.bricks()[std::size_t(id)];
      BrickRegion region = brick_region(volume_, brick.lo, brick.hi, reach_.ghosts);
      glm::ivec3 size = region.resident_hi - region.resident_lo;
      bytes += resident_bytes(volume_, region, VolumeStorage::filter_exact, 0, size.z);
    }
    if (bytes > most_bytes) most_bytes = bytes, most_device = worker->index;
    most_steps = std::max(most_steps, worker->last_step - worker->first_step);
  }
  std::uint64_t budget = options.device_memory ? *options.device_memory : workers_.front()->device->device_local_bytes();
  Residency mode = sequence_.steps() == 1 ? Residency::cache : options.residency;
  plan_ = plan_residency(mode, options.prefetch, most_steps, most_bytes, budget, most_device);
  prefetch_ = plan_.mode == Residency::async ? plan_.slots - 1 : 0;
  if (!plan_.note.empty() && sequence_.steps() > 1) notes_.push_back(plan_.note);
}

// Start-up fills what the mode keeps resident before the first frame: every step (cache), or the
// first slots' worth (async, stream), and compiles each device's pipeline.
void MultiDeviceRenderer::fill_initial_slots() {
  for (auto& worker : workers_) {
    if (worker->bricks.empty()) continue;
    int count = std::min(plan_.slots, worker->last_step - worker->first_step);
    for (int step = worker->first_step; step < worker->first_step + count; ++step) upload_step(*worker, step);
    for (const auto& [id, handle] : worker->bricks) {
      const Worker::Resident& r = worker->resident[id][std::size_t(slot_of(*worker, worker->first_step))];
      if (!r.empty) {
        worker->caster->warm_up(handle, slot_of(*worker, worker->first_step));
        break;
      }
    }
  }
}

std::pair<int, int> rank_bricks(const MultiDeviceOptions& options, int rank) {
  const int per_rank = options.devices * options.bricks_per_device;
  return {rank * per_rank, (rank + 1) * per_rank};
}

MultiDeviceRenderer::~MultiDeviceRenderer() = default;

void MultiDeviceRenderer::assign(int brick_id, Worker& worker) {
  const Brick& brick = partition_.bricks()[std::size_t(brick_id)];
  worker.bricks[brick_id] =
      worker.caster->add_brick(volume_, brick_region(volume_, brick.lo, brick.hi, reach_.ghosts), plan_.slots);
  std::lock_guard lock(worker.resident_mutex);
  worker.resident[brick_id] = std::vector<Worker::Resident>(std::size_t(plan_.slots));
}

int MultiDeviceRenderer::slot_of(const Worker& worker, int step) const {
  return ((step - worker.first_step) % plan_.slots + plan_.slots) % plan_.slots;
}

// The steps the worker renders after `step`, as far ahead as the ring reaches; playback loops. It
// stops before a step whose slot is taken, by `step` itself (the render about to read it) or by an
// earlier step of the list: when the step count is not a multiple of the ring, the steps either side
// of the wrap share a slot, and the later one is uploaded when its turn comes.
std::vector<int> MultiDeviceRenderer::steps_after(const Worker& worker, int step) const {
  std::vector<int> next;
  const int count = worker.last_step - worker.first_step;
  if (step < worker.first_step || step >= worker.last_step) return next;
  std::vector<bool> taken(std::size_t(plan_.slots), false);
  taken[std::size_t(slot_of(worker, step))] = true;
  for (int i = 1; i <= std::min(prefetch_, count - 1); ++i) {
    int s = worker.first_step + (step - worker.first_step + i) % count;
    if (taken[std::size_t(slot_of(worker, s))]) break;
    taken[std::size_t(slot_of(worker, s))] = true;
    next.push_back(s);
  }
  return next;
}

bool MultiDeviceRenderer::brick_empty_at(int brick_id, const Volume& volume) const {
  const Brick& brick = partition_.bricks()[std::size_t(brick_id)];
  // A static volume's bricks were judged at construction; empty ones were never assigned.
  if (sequence_.steps() == 1) return brick_empty(brick_id);
  return step_brick_empty(volume, transparency_, brick_region(volume_, brick.lo, brick.hi, reach_.ghosts));
}

// Uploads the worker's bricks of `step` that are not resident yet (empty ones are only marked).
void MultiDeviceRenderer::upload_step(Worker& worker, int step) {
  std::shared_ptr<const Volume> volume;
  for (const auto& [id, handle] : worker.bricks) {
    const int slot = slot_of(worker, step);
    {
      std::lock_guard lock(worker.resident_mutex);
      if (worker.resident[id][std::size_t(slot)].step == step) continue;
    }
    if (!volume) volume = sequence_.load(step);
    bool empty = brick_empty_at(id, *volume);
    if (!empty) worker.caster->upload(handle, slot, *volume);
    std::lock_guard lock(worker.resident_mutex);
    worker.resident[id][std::size_t(slot)] = {step, empty};
  }
}

void MultiDeviceRenderer::start_prefetch(Worker& worker, int step) {
  std::vector<int> next = steps_after(worker, step);
  if (next.empty()) return;
  worker.uploader = std::jthread([this, &worker, next] {
    try {
      for (int s : next) upload_step(worker, s);
    } catch (...) {
      worker.upload_failure = std::current_exception();
    }
  });
}

std::vector<std::string> MultiDeviceRenderer::transfer_queue_descriptions() const {
  std::vector<std::string> lines;
  for (const auto& w : workers_) {
    if (!w->alive) continue;
    const vk::QueueChoice& q = w->device->queues();
    lines.push_back("device " + std::to_string(w->index) + ": uploads on " + vk::to_string(q.kind) + " (family " +
                    std::to_string(q.transfer_family) + ", queue " + std::to_string(q.transfer_index) +
                    "; compute family " + std::to_string(q.compute_family) + ")");
  }
  return lines;
}


int MultiDeviceRenderer::devices_alive() const {
  int alive = 0;
  for (const auto& w : workers_) alive += w->alive;
  return alive;
}

int MultiDeviceRenderer::empty_bricks() const {
  int empty = 0;
  for (int id = 0; id < int(partition_.bricks().size()); ++id) empty += brick_empty(id);
  return empty;
}

int MultiDeviceRenderer::devices_lost() const { return int(workers_.size()) - devices_alive(); }

int MultiDeviceRenderer::uploads() const {
  int n = 0;
  for (const auto& w : workers_) n += w->caster ? w->caster->uploads() : 0;
  return n;
}

int MultiDeviceRenderer::dispatches() const {
  int n = 0;
  for (const auto& w : workers_) n += w->caster ? w->caster->dispatches() : 0;
  return n;
}

std::string MultiDeviceRenderer::device_name() const {
  for (const auto& w : workers_)
    if (w->alive) return w->device->name();
  return "none";
}

vk::Device& MultiDeviceRenderer::final_image_device() const {
  for (const auto& w : workers_)
    if (w->alive) return *w->device;
  throw std::runtime_error("no device is left");
}

void MultiDeviceRenderer::reassign_bricks_of(Worker& failed, std::vector<std::string>& events) {
  std::vector<Worker*> survivors;
  for (const auto& w : workers_)
    if (w->alive) survivors.push_back(w.get());
  if (survivors.empty())
    throw std::runtime_error("every device failed; the last: " + failed.failure);
  std::size_t next = 0;
  for (const auto& [brick_id, handle] : failed.bricks) {
    Worker& to = *survivors[next++ % survivors.size()];
    assign(brick_id, to);
    events.push_back("brick " + std::to_string(brick_id) + " moved to device " + std::to_string(to.index));
  }
  failed.bricks.clear();
  retire(failed);
}

// A dropped device keeps its VkDevice until the renderer goes: objects that others made on it (the
// GPU compositor's buffers on the final-image device) must be destroyed before it, and their owners
// learn of the drop only after the frame. Its own resources go now.
void MultiDeviceRenderer::retire(Worker& failed) {
  if (failed.uploader.joinable()) failed.uploader.join();
  failed.caster.reset();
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

void MultiDeviceRenderer::render_steps(std::span<const int> steps, std::span<const CameraRays> eyes, int width,
                                       int height, const RenderSettings& settings, const FrameCallback& on_frame) {
  const SampleReach needed = sample_reach(settings, volume_.spacing);
  if (needed.values > reach_.values || needed.ghosts > reach_.ghosts)
    throw std::invalid_argument("MultiDeviceRenderer: these render settings read " + std::to_string(needed.ghosts) +
                                " voxels past a brick, but it was built for " + std::to_string(reach_.ghosts) +
                                " (MultiDeviceOptions::reach)");
  for (int step : steps)
    if (step < 0 || step >= sequence_.steps())
      throw std::out_of_range("MultiDeviceRenderer: step " + std::to_string(step) + " of " +
                              std::to_string(sequence_.steps()));
  if (partition_mode_ == Partition::time) {
    render_time_ranges(steps, eyes, width, height, settings, on_frame);
    return;
  }
  for (std::size_t i = 0; i < steps.size(); ++i) on_frame(i, render_bricks(steps[i], eyes, width, height, settings));
}

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void inject_fault(std::optional<FaultKind>& fault) {
  FaultKind kind = *fault;
  fault.reset();
  if (kind == FaultKind::device_lost) throw vk::DeviceLostError(VK_ERROR_DEVICE_LOST, "injected: device lost");
  throw vk::OutOfDeviceMemoryError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "injected: out of device memory");
}

bool device_failure(const vk::VulkanError& e) {
  return e.result() == VK_ERROR_DEVICE_LOST || e.result() == VK_ERROR_OUT_OF_DEVICE_MEMORY ||
         e.result() == VK_ERROR_OUT_OF_HOST_MEMORY;
}

}  // namespace

// One worker's bricks of `step` into `frame`: waits for (or makes) the step's uploads, starts the
// next steps' uploads, then renders. Bricks already in frame (rendered before a device failed) are
// skipped.
void MultiDeviceRenderer::render_on(Worker& worker, int step, std::span<const CameraRays> eyes, int width, int height,
                                    const RenderSettings& settings, MultiDeviceFrame& frame, std::mutex& mutex) {
  if (worker.fault && fault_->frame == frames_rendered_) inject_fault(worker.fault);
  auto wait_start = std::chrono::steady_clock::now();
  if (worker.uploader.joinable()) worker.uploader.join();
  if (worker.upload_failure) std::rethrow_exception(std::exchange(worker.upload_failure, nullptr));
  upload_step(worker, step);
  double upload_wait_ms = ms_since(wait_start);
  start_prefetch(worker, step);
  const int slot = slot_of(worker, step);
  for (const auto& [brick_id, handle] : worker.bricks) {
    {
      std::lock_guard lock(mutex);
      if (frame.partials[std::size_t(brick_id)].brick == brick_id) continue;  // rendered before a device failed
    }
    Worker::Resident resident;
    {
      std::lock_guard lock(worker.resident_mutex);
      resident = worker.resident[brick_id][std::size_t(slot)];
    }
    if (resident.empty) continue;
    auto [lo, hi] = partition_.world_bounds(brick_id, volume_);
    std::vector<Rect> footprints;
    for (const CameraRays& rays : eyes) footprints.push_back(screen_footprint(rays, width, height, lo, hi));
    FrameTimings timings;
    std::vector<PartialImage> partials =
        worker.caster->render_partials(handle, slot, eyes, width, height, footprints, settings, &timings);
    upload_wait_ms += timings.upload_wait_ms;
    std::lock_guard lock(mutex);
    frame.partials[std::size_t(brick_id)] = std::move(partials[0]);
    frame.partials[std::size_t(brick_id)].brick = brick_id;  // the caster numbers by its handles
    if (partials.size() > 1) frame.second_eye_partials[std::size_t(brick_id)] = std::move(partials[1]);
    frame.readback_ms += timings.readback_ms;
    frame.samples += timings.samples;
  }
  uint64_t uploaded = worker.caster->upload_stats().bytes;
  std::lock_guard lock(mutex);
  frame.upload_wait_ms = std::max(frame.upload_wait_ms, upload_wait_ms);
  frame.uploaded_bytes += uploaded - std::exchange(worker.uploaded_reported, uploaded);
}

MultiDeviceFrame MultiDeviceRenderer::render_bricks(int step, std::span<const CameraRays> eyes, int width, int height,
                                                    const RenderSettings& settings) {
  MultiDeviceFrame frame;
  frame.step = step;
  frame.partials.resize(partition_.bricks().size());
  if (eyes.size() > 1) frame.second_eye_partials.resize(partition_.bricks().size());
  std::mutex mutex;
  std::exception_ptr unexpected;  // any other failure ends the frame, rethrown on this thread
  auto start = std::chrono::steady_clock::now();
  auto run_worker = [&](Worker& worker) {
    try {
      render_on(worker, step, eyes, width, height, settings, frame, mutex);
    } catch (const vk::VulkanError& e) {
      if (!device_failure(e)) {
        std::lock_guard lock(mutex);
        if (!unexpected) unexpected = std::current_exception();
        return;
      }
      worker.alive = false;
      worker.failure = e.what();
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!unexpected) unexpected = std::current_exception();
    }
  };
  for (bool again = true; again;) {
    std::vector<std::jthread> threads;
    for (const auto& w : workers_)
      if (w->alive && !w->bricks.empty()) threads.emplace_back([&, worker = w.get()] { run_worker(*worker); });
    threads.clear();  // joins
    if (unexpected) std::rethrow_exception(unexpected);
    again = false;
    for (const auto& w : workers_)
      if (!w->alive && !w->bricks.empty()) {
        frame.events.push_back("device " + std::to_string(w->index) + " dropped: " + w->failure);
        reassign_bricks_of(*w, frame.events);
        again = true;
      }
  }
  frame.render_ms = ms_since(start);
  ++frames_rendered_;
  for (std::size_t i = 0; i < frame.partials.size(); ++i) frame.partials[i].brick = int(i);
  for (std::size_t i = 0; i < frame.second_eye_partials.size(); ++i) frame.second_eye_partials[i].brick = int(i);
  return frame;
}

MultiDeviceRenderer::Worker& MultiDeviceRenderer::owner_of(int step) {
  for (const auto& w : workers_)
    if (w->alive && step >= w->first_step && step < w->last_step) return *w;
  for (const auto& w : workers_)
    if (w->alive) return *w;
  throw std::runtime_error("no device is left");
}

// --partition time: each device renders its own steps of the list, one after another, while the
// others render theirs. A device that fails leaves its steps to a survivor.
void MultiDeviceRenderer::render_time_ranges(std::span<const int> steps, std::span<const CameraRays> eyes, int width,
                                             int height, const RenderSettings& settings,
                                             const FrameCallback& on_frame) {
  std::vector<bool> done(steps.size(), false);
  std::mutex mutex;
  std::exception_ptr unexpected;
  std::vector<std::string> events;
  for (bool again = true; again;) {
    std::map<Worker*, std::vector<std::size_t>> work;
    for (std::size_t i = 0; i < steps.size(); ++i)
      if (!done[i]) work[&owner_of(steps[i])].push_back(i);
    std::vector<std::jthread> threads;
    for (auto& [worker, indices] : work)
      threads.emplace_back([&, worker = worker, indices = indices] {
        try {
          if (worker->bricks.empty()) assign(0, *worker);
          for (std::size_t i : indices) {
            MultiDeviceFrame frame;
            frame.step = steps[i];
            frame.device = worker->index;
            frame.partials.resize(1);
            if (eyes.size() > 1) frame.second_eye_partials.resize(1);
            auto start = std::chrono::steady_clock::now();
            std::mutex frame_mutex;
            render_on(*worker, steps[i], eyes, width, height, settings, frame, frame_mutex);
            frame.render_ms = ms_since(start);
            frame.partials[0].brick = 0;
            if (eyes.size() > 1) frame.second_eye_partials[0].brick = 0;
            std::lock_guard lock(mutex);
            if (!events.empty()) frame.events = std::exchange(events, {});
            on_frame(i, std::move(frame));
            done[i] = true;
          }
        } catch (const vk::VulkanError& e) {
          std::lock_guard lock(mutex);
          if (!device_failure(e)) {
            if (!unexpected) unexpected = std::current_exception();
            return;
          }
          worker->alive = false;
          worker->failure = e.what();
        } catch (...) {
          std::lock_guard lock(mutex);
          if (!unexpected) unexpected = std::current_exception();
        }
      });
    threads.clear();
    if (unexpected) std::rethrow_exception(unexpected);
    again = false;
    for (const auto& w : workers_)
      if (!w->alive && w->caster) {
        events.push_back("device " + std::to_string(w->index) + " dropped: " + w->failure +
                         "; its time steps go to another device");
        w->bricks.clear();
        retire(*w);
        again = true;
      }
    if (again && devices_alive() == 0) throw std::runtime_error("every device failed; the last: " + events.back());
  }
  ++frames_rendered_;
}

}  // namespace strata
