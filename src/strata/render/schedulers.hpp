#pragma once
// The two ways the devices share frames, over the device pool's one failover path (DevicePool::run
// catches, retire tears down):
//   --partition bricks: every device renders its bricks of each step; a dropped device's bricks go
//                       to the survivors and the frame completes with the same image.
//   --partition time:   each device renders its range of steps, the devices in parallel; a dropped
//                       device's remaining steps go to a survivor.
// Both throw Cancelled after the round in which a device saw the options' cancel flag (the devices
// dropped in it handled first), and std::runtime_error when no device is left.
#include <functional>
#include <span>

#include "strata/render/brick_layout.hpp"
#include "strata/render/device_lane.hpp"
#include "strata/render/device_pool.hpp"
#include "strata/render/multi_device_frame.hpp"

namespace strata {

using OnFrame = std::function<void(std::size_t index, MultiDeviceFrame&& frame)>;

// One step on every device that holds bricks: partials indexed by brick id.
MultiDeviceFrame render_bricks_of_step(DevicePool& pool, const BrickLayout& layout, int step,
                                       const FrameRequest& request);
// Each step by the device that owns it; frames go to on_frame as they are done, one call at a time
// (from the devices' threads).
void render_time_ranges(DevicePool& pool, std::span<const int> steps, const FrameRequest& request,
                        const OnFrame& on_frame);

}  // namespace strata
