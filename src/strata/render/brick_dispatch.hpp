#pragma once
// Dispatch and read-back on one device: the frame's output image, parameter blocks, sample counts and
// read-back buffer, and a command buffer per brick of a frame. Every brick is submitted at once, each
// waiting on the device for its own slot's upload (so a brick renders while the next ones are still on
// the transfer queue), and the host waits once, for the last, then copies each brick's pixels out.
// Dispatch i writes the shared output image and copies its rectangles to its own range of the
// read-back buffer; the next dispatch overwrites the image after that copy (a barrier at its start,
// whose scope reaches back over the earlier submissions on the queue). Used from one host thread at a
// time.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/partial_image.hpp"
#include "strata/render/slot_bindings.hpp"
#include "strata/shaders/ray_cast_params.h"
#include "strata/vk/device.hpp"
#include "strata/vk/gpu_resources.hpp"

namespace strata {

// One brick's dispatch: both eyes of a stereo pair (or one eye), the eyes' rectangles stored one
// below the other in the output image.
struct DispatchJob {
  VkPipeline pipeline = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  shared::RayCastParams params{};
  std::span<const Rect> footprints;  // one per eye, 1 or 2
  // Images the compute queue takes ownership of first (uploaded on another queue family), or null.
  std::array<VkImage, 2> acquire{VK_NULL_HANDLE, VK_NULL_HANDLE};
  vk::SyncPoint uploaded;  // the dispatch waits for it on the device
};

struct DispatchResult {
  std::vector<std::vector<glm::vec4>> pixels;  // per eye, its rectangle's pixels, row-major
  uint64_t samples = 0;
};

class BrickDispatch {
 public:
  BrickDispatch(vk::Device& device, VkPipelineLayout layout);
  // Waits for the last submission, so that nothing it reads is destroyed under it.
  ~BrickDispatch();
  BrickDispatch(const BrickDispatch&) = delete;
  BrickDispatch& operator=(const BrickDispatch&) = delete;

  // Makes room for these jobs; true when the buffers or output changed, so every slot's set must be
  // written again (bindings()) before submit.
  bool reserve(std::span<const DispatchJob> jobs);
  FrameBindings bindings() const;
  // Waits until the last submission is done.
  void wait_idle() { device_.wait(last_submitted_); }
  // Records and submits every job, each after its upload. Returns the last one's point: once it is
  // reached, so are the others' (one queue, in submission order).
  vk::SyncPoint submit(std::span<const DispatchJob> jobs);
  // Once submit's point is reached (the caller waits): each job's pixels and sample count.
  std::vector<DispatchResult> read_back(std::span<const DispatchJob> jobs) const;

 private:
  void record(vk::CommandBuffer& commands, const DispatchJob& job, std::size_t index,
              VkDeviceSize readback_offset);

  vk::Device& device_;
  VkPipelineLayout layout_;
  VkDeviceSize params_stride_ = 0;  // sizeof(RayCastParams) rounded up to the device's offset alignment
  std::size_t job_capacity_ = 0;    // parameter blocks and sample-count ranges
  // Sized for the largest image rendered so far; a footprint uses its top-left corner.
  int output_width_ = 0, output_height_ = 0;
  VkDeviceSize counts_range_ = 0, counts_stride_ = 0;
  vk::Image output_image_;
  vk::Buffer params_;
  vk::Buffer sample_counts_;
  vk::Buffer readback_;
  std::vector<vk::CommandBuffer> commands_;  // one per job, grown with job_capacity_
  vk::SyncPoint last_submitted_;
};

}  // namespace strata
