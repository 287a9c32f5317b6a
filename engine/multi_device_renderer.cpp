#include "multi_device_renderer.hpp"

#include <chrono>
#include <exception>
#include <stdexcept>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include "ray_cast_setup.hpp"
#include "screen_footprint.hpp"
#include "vulkan/ray_caster.hpp"
#include "vulkan/vk_check.hpp"

namespace strata {

struct MultiDeviceRenderer::Worker {
  int index = 0;
  std::unique_ptr<vk::Device> device;
  std::unique_ptr<RayCaster> caster;
  std::map<int, int> bricks;  // partition brick id -> the caster's handle
  bool alive = true;
  bool fault_pending = false;
  std::optional<FaultKind> fault;
  std::string failure;
};

std::optional<FaultInjection> fault_from_environment() {
  const char* value = std::getenv("STRATA_FAULT");
  if (value == nullptr || *value == '\0') return std::nullopt;
  std::string text(value);
  auto colon = text.find(':');
  std::string kind = text.substr(0, colon);
  FaultInjection fault;
  if (kind == "device-lost") fault.kind = FaultKind::device_lost;
  else if (kind == "out-of-memory") fault.kind = FaultKind::out_of_memory;
  else colon = std::string::npos;
  try {
    if (colon == std::string::npos) throw std::invalid_argument(text);
    fault.device = std::stoi(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw InputError("STRATA_FAULT: expected device-lost:K or out-of-memory:K, got '" + text + "'");
  }
  return fault;
}

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume,
                                         const TransferFunction& transfer_function, MultiDeviceOptions options)
    : MultiDeviceRenderer(instance, volume, transfer_function,
                          BrickPartition::build(volume, transfer_function,
                                                options.ranks * options.devices * options.bricks_per_device,
                                                options.devices * options.bricks_per_device),
                          options) {}

MultiDeviceRenderer::MultiDeviceRenderer(const vk::Instance& instance, const Volume& volume,
                                         const TransferFunction& transfer_function, BrickPartition partition,
                                         MultiDeviceOptions options)
    : volume_(volume), transfer_function_(transfer_function), partition_(std::move(partition)), fault_(options.fault) {
  if (partition_.bricks().size() != std::size_t(options.ranks * options.devices * options.bricks_per_device))
    throw std::invalid_argument("MultiDeviceRenderer: the partition has " + std::to_string(partition_.bricks().size()) +
                                " bricks, not ranks * devices * bricks_per_device");
  if (options.rank < 0 || options.rank >= options.ranks)
    throw std::invalid_argument("MultiDeviceRenderer: rank " + std::to_string(options.rank) + " of " +
                                std::to_string(options.ranks));
  for (int i = 0; i < options.devices; ++i) {
    auto worker = std::make_unique<Worker>();
    worker->index = i;
    worker->device = std::make_unique<vk::Device>(instance, std::size_t(i));  // round-robin over GPUs
    worker->caster = std::make_unique<RayCaster>(*worker->device, transfer_function);
    if (fault_ && fault_->device == i) worker->fault = fault_->kind;
    workers_.push_back(std::move(worker));
  }
  // Consecutive bricks of the kd-tree (depth-first order) go to the same device: spatial neighbours
  // share a device, so its partials could be composited locally before the global exchange.
  auto [first, last] = rank_bricks(options, options.rank);
  for (int id = first; id < last; ++id)
    if (!partition_.bricks()[std::size_t(id)].empty)
      assign(id, *workers_[std::size_t((id - first) * options.devices / (last - first))]);
}

std::pair<int, int> rank_bricks(const MultiDeviceOptions& options, int rank) {
  const int per_rank = options.devices * options.bricks_per_device;
  return {rank * per_rank, (rank + 1) * per_rank};
}

MultiDeviceRenderer::~MultiDeviceRenderer() = default;

void MultiDeviceRenderer::assign(int brick_id, Worker& worker) {
  const Brick& brick = partition_.bricks()[std::size_t(brick_id)];
  worker.bricks[brick_id] = worker.caster->add_brick(volume_, brick_region(volume_, brick.lo, brick.hi));
}

int MultiDeviceRenderer::devices_alive() const {
  int alive = 0;
  for (const auto& w : workers_) alive += w->alive;
  return alive;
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
  failed.caster.reset();  // its resources go before its device does
  failed.device.reset();
}

MultiDeviceFrame MultiDeviceRenderer::render(const CameraRays& rays, int width, int height,
                                             const RenderSettings& settings) {
  return render(std::span(&rays, 1), width, height, settings);
}

MultiDeviceFrame MultiDeviceRenderer::render(std::span<const CameraRays> eyes, int width, int height,
                                             const RenderSettings& settings) {
  MultiDeviceFrame frame;
  frame.partials.resize(partition_.bricks().size());
  if (eyes.size() > 1) frame.second_eye_partials.resize(partition_.bricks().size());
  std::mutex mutex;
  std::exception_ptr unexpected;  // any other failure ends the frame, rethrown on this thread
  auto start = std::chrono::steady_clock::now();
  // Bricks already rendered this frame are not rendered again after a device fails.
  std::vector<bool> done(partition_.bricks().size(), false);
  auto run_worker = [&](Worker& worker) {
    try {
      if (worker.fault && fault_->frame == frames_rendered_) {
        FaultKind kind = *worker.fault;
        worker.fault.reset();
        if (kind == FaultKind::device_lost) throw vk::DeviceLostError(VK_ERROR_DEVICE_LOST, "injected: device lost");
        throw vk::OutOfDeviceMemoryError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "injected: out of device memory");
      }
      for (const auto& [brick_id, handle] : worker.bricks) {
        if (done[std::size_t(brick_id)]) continue;
        auto [lo, hi] = partition_.world_bounds(brick_id, volume_);
        std::vector<Rect> footprints;
        for (const CameraRays& rays : eyes) footprints.push_back(screen_footprint(rays, width, height, lo, hi));
        FrameTimings timings;
        std::vector<PartialImage> partials =
            worker.caster->render_partials(handle, eyes, width, height, footprints, settings, &timings);
        std::lock_guard lock(mutex);
        frame.partials[std::size_t(brick_id)] = std::move(partials[0]);
        if (partials.size() > 1) frame.second_eye_partials[std::size_t(brick_id)] = std::move(partials[1]);
        frame.readback_ms += timings.readback_ms;
        frame.samples += timings.samples;
        done[std::size_t(brick_id)] = true;
      }
    } catch (const vk::VulkanError& e) {
      if (e.result() != VK_ERROR_DEVICE_LOST && e.result() != VK_ERROR_OUT_OF_DEVICE_MEMORY &&
          e.result() != VK_ERROR_OUT_OF_HOST_MEMORY) {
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
  frame.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++frames_rendered_;
  for (std::size_t i = 0; i < frame.partials.size(); ++i) frame.partials[i].brick = int(i);
  for (std::size_t i = 0; i < frame.second_eye_partials.size(); ++i) frame.second_eye_partials[i].brick = int(i);
  return frame;
}

}  // namespace strata
