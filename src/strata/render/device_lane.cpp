#include "strata/render/device_lane.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "strata/core/errors.hpp"
#include "strata/partition/screen_footprint.hpp"

namespace strata {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

DeviceLane::DeviceLane(int index, vk::Device& device, const DeviceLaneCreateInfo& info)
    : index_(index),
      layout_(*info.ring.layout),
      cancel_(info.ring.cancel),
      caster_(device, *info.transfer_function, RayCastProgram::emission_absorption, VolumeStorage::filter_exact,
              info.staging_slot_bytes),
      ring_(caster_, info.ring) {}

std::vector<int> DeviceLane::bricks() const {
  std::vector<int> ids;
  for (const auto& [id, handle] : ring_.bricks()) ids.push_back(id);
  return ids;
}

void DeviceLane::add_brick(int brick) {
  ring_.add_brick(brick, caster_.add_brick(layout_.volume(), layout_.region(brick), ring_.slots()));
}

void DeviceLane::fill_initial_slots() {
  if (!has_bricks()) return;
  const StepRange& range = ring_.steps();
  int count = std::min(ring_.slots(), range.count());
  for (int step = range.first; step < range.first + count; ++step) ring_.upload_step(step);
  for (const auto& [id, handle] : ring_.bricks())
    if (!ring_.resident(id, range.first).empty) {
      caster_.warm_up(handle, ring_.slot_of(range.first));
      break;
    }
}

void DeviceLane::throw_if_cancelled() const {
  if (cancel_ != nullptr && cancel_->load()) throw Cancelled();
}

// The frame's own uploads (waiting for the ring's prefetch first), then the next steps' prefetch.
// Returns how long the frame waited.
double DeviceLane::make_resident(int step) {
  auto start = std::chrono::steady_clock::now();
  ring_.finish_prefetch();
  ring_.upload_step(step);
  double waited_ms = ms_since(start);
  ring_.prefetch_after(step);
  return waited_ms;
}

DeviceLane::Jobs DeviceLane::jobs_of(int step, const FrameRequest& request, const MultiDeviceFrame& frame,
                                     std::mutex& frame_mutex) const {
  Jobs jobs;
  jobs.footprints.reserve(ring_.bricks().size());  // the jobs' spans point into it
  for (const auto& [id, handle] : ring_.bricks()) {
    {
      std::lock_guard lock(frame_mutex);
      if (frame.partials[std::size_t(id)].brick == id) continue;  // rendered before a device failed
    }
    if (ring_.resident(id, step).empty) continue;
    throw_if_cancelled();
    auto [lo, hi] = layout_.bounds(id);
    std::array<Rect, 2>& rects = jobs.footprints.emplace_back();
    for (std::size_t eye = 0; eye < request.eyes.size(); ++eye)
      rects[eye] = screen_footprint(request.eyes[eye], request.width, request.height, lo, hi);
    jobs.bricks.push_back({handle, ring_.slot_of(step), std::span(rects.data(), request.eyes.size())});
    jobs.ids.push_back(id);
  }
  return jobs;
}

void DeviceLane::render(int step, const FrameRequest& request, MultiDeviceFrame& frame, std::mutex& frame_mutex) {
  const double upload_wait_ms = make_resident(step);
  const Jobs jobs = jobs_of(step, request, frame, frame_mutex);
  FrameTimings timings;
  std::vector<std::vector<PartialImage>> partials =
      caster_.render_bricks(jobs.bricks, request.eyes, request.width, request.height, request.settings, &timings);
  uint64_t uploaded = caster_.upload_stats().bytes;
  std::lock_guard lock(frame_mutex);
  for (std::size_t i = 0; i < jobs.ids.size(); ++i) {
    const std::size_t id = std::size_t(jobs.ids[i]);
    frame.partials[id] = std::move(partials[i][0]);
    frame.partials[id].brick = jobs.ids[i];  // the caster numbers by its handles
    if (partials[i].size() > 1) frame.second_eye_partials[id] = std::move(partials[i][1]);
  }
  frame.readback_ms += timings.readback_ms;
  frame.samples += timings.samples;
  frame.upload_wait_ms = std::max(frame.upload_wait_ms, upload_wait_ms + timings.upload_wait_ms);
  frame.uploaded_bytes += uploaded - std::exchange(uploaded_reported_, uploaded);
}

}  // namespace strata
