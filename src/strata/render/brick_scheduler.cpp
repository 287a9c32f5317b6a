// --partition bricks (schedulers.hpp).
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <string>

#include "strata/core/errors.hpp"
#include "strata/render/brick_assignment.hpp"
#include "strata/render/schedulers.hpp"

namespace strata {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// A dropped device's bricks go to the survivors, which upload them when they render them.
void move_bricks_of(DevicePool& pool, int failed, std::vector<std::string>& events) {
  events.push_back("device " + std::to_string(failed) + " dropped: " + pool.failure(failed));
  std::vector<int> survivors = pool.alive_devices();
  if (survivors.empty()) throw std::runtime_error("every device failed; the last: " + pool.failure(failed));
  for (auto [brick, to] : spread_bricks(pool.lane(failed)->bricks(), survivors)) {
    pool.lane(to)->add_brick(brick);
    events.push_back("brick " + std::to_string(brick) + " moved to device " + std::to_string(to));
  }
  pool.retire(failed);
}

}  // namespace

MultiDeviceFrame render_bricks_of_step(DevicePool& pool, const BrickLayout& layout, int step,
                                       const FrameRequest& request) {
  MultiDeviceFrame frame;
  frame.step = step;
  frame.partials.resize(std::size_t(layout.size()));
  if (request.eyes.size() > 1) frame.second_eye_partials.resize(std::size_t(layout.size()));
  std::mutex mutex;
  auto start = std::chrono::steady_clock::now();
  for (bool again = true; again;) {
    DevicePool::Round round = pool.run(pool.working_devices(), [&](DeviceLane& lane) {
      pool.inject_fault(lane.index());
      lane.render(step, request, frame, mutex);
    });
    for (int failed : round.dropped) move_bricks_of(pool, failed, frame.events);
    if (round.unexpected) std::rethrow_exception(round.unexpected);
    if (round.cancelled) throw Cancelled();
    again = !round.dropped.empty();  // the survivors render the moved bricks
  }
  frame.render_ms = ms_since(start);
  pool.frame_done();
  for (std::size_t i = 0; i < frame.partials.size(); ++i) frame.partials[i].brick = int(i);
  for (std::size_t i = 0; i < frame.second_eye_partials.size(); ++i) frame.second_eye_partials[i].brick = int(i);
  return frame;
}

}  // namespace strata
