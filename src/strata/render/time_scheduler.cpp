// --partition time (schedulers.hpp).
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "strata/core/errors.hpp"
#include "strata/render/schedulers.hpp"

namespace strata {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The device whose range holds the step, else (its owner was dropped) the first survivor.
int owner_of(const DevicePool& pool, int step) {
  std::vector<int> alive = pool.alive_devices();
  if (alive.empty()) throw std::runtime_error("no device is left");
  for (int i : alive)
    if (pool.lane(i)->steps().contains(step)) return i;
  return alive.front();
}

MultiDeviceFrame render_one(DevicePool& pool, DeviceLane& lane, int step, const FrameRequest& request) {
  MultiDeviceFrame frame;
  frame.step = step;
  frame.device = lane.index();
  frame.partials.resize(1);
  if (request.eyes.size() > 1) frame.second_eye_partials.resize(1);
  auto start = std::chrono::steady_clock::now();
  std::mutex frame_mutex;
  pool.inject_fault(lane.index());
  lane.render(step, request, frame, frame_mutex);
  frame.render_ms = ms_since(start);
  frame.partials[0].brick = 0;
  if (request.eyes.size() > 1) frame.second_eye_partials[0].brick = 0;
  return frame;
}

}  // namespace

void render_time_ranges(DevicePool& pool, std::span<const int> steps, const FrameRequest& request,
                        const OnFrame& on_frame) {
  std::vector<bool> done(steps.size(), false);
  std::mutex mutex;  // on_frame, done and events
  std::vector<std::string> events;
  for (bool again = true; again;) {
    std::map<int, std::vector<std::size_t>> work;  // by device: indices into steps
    for (std::size_t i = 0; i < steps.size(); ++i)
      if (!done[i]) work[owner_of(pool, steps[i])].push_back(i);
    std::vector<int> devices;
    for (const auto& [device, indices] : work) devices.push_back(device);
    DevicePool::Round round = pool.run(devices, [&](DeviceLane& lane) {
      if (!lane.has_bricks()) lane.add_brick(0);  // a survivor with no range of its own
      for (std::size_t i : work.at(lane.index())) {
        MultiDeviceFrame frame = render_one(pool, lane, steps[i], request);
        std::lock_guard lock(mutex);
        if (!events.empty()) frame.events = std::exchange(events, {});
        on_frame(i, std::move(frame));
        done[i] = true;
      }
    });
    for (int failed : round.dropped) {
      events.push_back("device " + std::to_string(failed) + " dropped: " + pool.failure(failed) +
                       "; its time steps go to another device");
      pool.retire(failed);
    }
    if (!round.dropped.empty() && pool.alive_devices().empty())
      throw std::runtime_error("every device failed; the last: " + events.back());
    if (round.unexpected) std::rethrow_exception(round.unexpected);
    if (round.cancelled) throw Cancelled();
    again = !round.dropped.empty();
  }
  pool.frame_done();
}

}  // namespace strata
