#include "strata/render/brick_dispatch.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "strata/vk/transfer_queue.hpp"

namespace strata {
namespace {

constexpr uint32_t kWorkgroupSize = 16;  // 16 x 16: the best or tied-best shape on lavapipe

uint32_t group_count(int pixels) { return (uint32_t(pixels) + kWorkgroupSize - 1) / kWorkgroupSize; }

VkDeviceSize align_up(VkDeviceSize value, VkDeviceSize alignment) {
  return (value + alignment - 1) / alignment * alignment;
}

// The output a job needs: its widest eye, its tallest, and both eyes' rows stacked.
struct JobExtent {
  int most_width = 0, most_height = 0, rows = 0;
  std::size_t area = 0;  // pixels read back, both eyes
};

JobExtent extent_of(std::span<const Rect> footprints) {
  JobExtent e;
  for (const Rect& f : footprints) {
    e.most_width = std::max(e.most_width, f.width);
    e.most_height = std::max(e.most_height, f.height);
    e.rows += f.height;
    e.area += f.area();
  }
  return e;
}

}  // namespace

BrickDispatch::BrickDispatch(vk::Device& device, VkPipelineLayout layout)
    : device_(device),
      layout_(layout),
      params_stride_(align_up(sizeof(shared::RayCastParams), device.limits().minUniformBufferOffsetAlignment)) {}

BrickDispatch::~BrickDispatch() {
  try {
    device_.wait(last_submitted_);
  } catch (...) {
    // A lost device finishes nothing: the device's own teardown waits for what it can.
  }
}

bool BrickDispatch::reserve(std::span<const DispatchJob> jobs) {
  int width = output_width_, height = output_height_;
  std::size_t pixels = 0;
  for (const DispatchJob& job : jobs) {
    JobExtent e = extent_of(job.footprints);
    width = std::max(width, e.most_width);
    height = std::max(height, e.rows);
    pixels += e.area;
  }
  bool changed = false;
  if (width > output_width_ || height > output_height_) {
    output_image_ = vk::Image(device_, {VK_IMAGE_TYPE_2D, VK_FORMAT_R32G32B32A32_SFLOAT,
                                        {uint32_t(width), uint32_t(height), 1},
                                        VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT});
    output_width_ = width;
    output_height_ = height;
    changed = true;
  }
  if (changed || jobs.size() > job_capacity_) {
    job_capacity_ = std::max(job_capacity_, jobs.size());
    // Enough for two eyes whose rectangles together fill the output.
    counts_range_ = 2 * VkDeviceSize(group_count(width)) * group_count(height) * sizeof(uint32_t);
    counts_stride_ = align_up(counts_range_, device_.limits().minStorageBufferOffsetAlignment);
    sample_counts_ = vk::Buffer(device_, counts_stride_ * job_capacity_, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                vk::MemoryAccess::host_mapped);
    params_ = vk::Buffer(device_, params_stride_ * job_capacity_, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                         vk::MemoryAccess::host_mapped);
    while (commands_.size() < job_capacity_) commands_.push_back(device_.allocate_command_buffer());
    changed = true;
  }
  const VkDeviceSize readback_bytes = std::max<VkDeviceSize>(VkDeviceSize(pixels) * sizeof(glm::vec4), sizeof(glm::vec4));
  if (readback_.size() < readback_bytes)
    readback_ = vk::Buffer(device_, readback_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryAccess::host_mapped);
  return changed;
}

FrameBindings BrickDispatch::bindings() const {
  return {params_.get(), sizeof(shared::RayCastParams), output_image_.view(), sample_counts_.get(), counts_range_};
}

vk::SyncPoint BrickDispatch::submit(std::span<const DispatchJob> jobs) {
  VkDeviceSize readback_offset = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::memcpy(params_.mapped() + i * params_stride_, &jobs[i].params, sizeof(shared::RayCastParams));
    record(commands_[i], jobs[i], i, readback_offset);
    readback_offset += VkDeviceSize(extent_of(jobs[i].footprints).area) * sizeof(glm::vec4);
    last_submitted_ = device_.submit(commands_[i], std::span(&jobs[i].uploaded, 1));
  }
  return last_submitted_;
}

void BrickDispatch::record(vk::CommandBuffer& commands, const DispatchJob& job, std::size_t index,
                           VkDeviceSize readback_offset) {
  VkCommandBuffer cb = commands.get();
  commands.begin();
  for (VkImage image : job.acquire)
    if (image != VK_NULL_HANDLE) vk::acquire_uploaded_image(cb, device_, image);
  // The image's contents before are discarded: UNDEFINED -> GENERAL, after the last copy read it (the
  // previous brick's, or the previous frame's).
  vk::image_barrier(cb, output_image_.get(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                    VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, job.pipeline);
  const uint32_t offsets[] = {uint32_t(index * params_stride_), uint32_t(index * counts_stride_)};
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &job.set, 2, offsets);
  JobExtent e = extent_of(job.footprints);
  vkCmdDispatch(cb, group_count(e.most_width), group_count(e.most_height), uint32_t(job.footprints.size()));
  vk::image_barrier(cb, output_image_.get(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
  // Each eye's rectangle is copied tightly packed, eye 1's after eye 0's (stored below it).
  VkBufferImageCopy regions[2] = {};
  uint32_t count = 0;
  VkDeviceSize offset = readback_offset;
  int row = 0;
  for (const Rect& f : job.footprints) {
    if (!f.empty()) {
      VkBufferImageCopy& region = regions[count++];
      region.bufferOffset = offset;
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageOffset = {0, row, 0};
      region.imageExtent = {uint32_t(f.width), uint32_t(f.height), 1};
    }
    offset += VkDeviceSize(f.area()) * sizeof(glm::vec4);
    row += f.height;
  }
  if (count > 0)
    vkCmdCopyImageToBuffer(cb, output_image_.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.get(), count,
                           regions);
  // Both the copied pixels and the shader's sample counts are read by the host after the wait.
  vk::memory_barrier(cb, VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  commands.end();
}

std::vector<DispatchResult> BrickDispatch::read_back(std::span<const DispatchJob> jobs) const {
  std::vector<DispatchResult> results(jobs.size());
  const glm::vec4* pixels = reinterpret_cast<const glm::vec4*>(readback_.mapped());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    for (const Rect& f : jobs[i].footprints) {
      results[i].pixels.emplace_back(pixels, pixels + f.area());
      pixels += f.area();
    }
    JobExtent e = extent_of(jobs[i].footprints);
    const auto* counts = reinterpret_cast<const uint32_t*>(sample_counts_.mapped() + i * counts_stride_);
    std::size_t groups = std::size_t(group_count(e.most_width)) * group_count(e.most_height) * jobs[i].footprints.size();
    results[i].samples = std::accumulate(counts, counts + groups, uint64_t(0));
  }
  return results;
}

}  // namespace strata
