#pragma once
// One device's share of the work: its ray caster, its bricks and their step ring, and how it renders
// its bricks of a step into a frame. A lane is driven from its device's worker thread (the device
// pool's), one call at a time; its ring's uploader is the only other thread that touches it.
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "strata/core/camera.hpp"
#include "strata/core/scene.hpp"
#include "strata/render/brick_layout.hpp"
#include "strata/render/multi_device_frame.hpp"
#include "strata/render/ray_caster.hpp"
#include "strata/render/step_ring.hpp"
#include "strata/vk/device.hpp"

namespace strata {

// What every device renders of a frame.
struct FrameRequest {
  std::span<const CameraRays> eyes;  // 1, or 2 for a stereo pair
  int width = 0, height = 0;
  const RenderSettings& settings;
};

struct DeviceLaneCreateInfo {
  const TransferFunction* transfer_function = nullptr;
  VkDeviceSize staging_slot_bytes = 0;
  StepRingCreateInfo ring;  // its sequence, layout, steps, slots, prefetch, cancel flag and progress
};

class DeviceLane {
 public:
  DeviceLane(int index, vk::Device& device, const DeviceLaneCreateInfo& info);

  int index() const { return index_; }
  const StepRange& steps() const { return ring_.steps(); }
  bool has_bricks() const { return !ring_.bricks().empty(); }
  std::vector<int> bricks() const;
  // The brick's slots on this device, empty until a step is uploaded into them.
  void add_brick(int brick);
  // Start-up: the steps the residency keeps from the start (every step: cache; the first slots'
  // worth: async, stream), and the pipeline compiled.
  void fill_initial_slots();
  // Another transfer function, uploading no brick again (StepRing::set_transfer_function).
  void set_transfer_function(const TransferFunction& transfer_function) { ring_.set_transfer_function(transfer_function); }
  // Returns once the ring's uploader has finished what it was given (it reads the layout).
  void wait_for_uploads() { ring_.finish_prefetch(); }
  // The layout's judgement changed (another clipping): which resident steps render.
  void judge_again() { ring_.judge_again(); }
  // The bricks of `step` not in their slots yet (one added since), uploaded now.
  void upload_missing(int step) { ring_.upload_step(step); }
  // Its bricks of `step` into `frame` (indexed by brick id), skipping bricks already there (rendered
  // before a device failed): waits for (or makes) the step's uploads, starts the next steps' uploads,
  // then renders every brick in one submission. Throws Cancelled when the options' flag is set.
  void render(int step, const FrameRequest& request, MultiDeviceFrame& frame, std::mutex& frame_mutex);

  const RayCaster& caster() const { return caster_; }
  RayCaster& caster() { return caster_; }

 private:
  // A frame's bricks for the caster: their ids, a rectangle per eye each, and the jobs (spans into
  // the rectangles).
  struct Jobs {
    std::vector<int> ids;
    std::vector<std::array<Rect, 2>> footprints;
    std::vector<BrickJob> bricks;
  };
  double make_resident(int step);
  Jobs jobs_of(int step, const FrameRequest& request, const MultiDeviceFrame& frame, std::mutex& frame_mutex) const;
  void throw_if_cancelled() const;

  int index_;
  const BrickLayout& layout_;
  const std::atomic<bool>* cancel_;
  RayCaster caster_;
  StepRing ring_;  // declared after the caster: its uploader stops before the caster goes
  uint64_t uploaded_reported_ = 0;  // bytes of the caster's uploads already counted in a frame
};

}  // namespace strata
