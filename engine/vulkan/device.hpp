#pragma once
// One logical device with its compute queue, a command pool and the queue's timeline semaphore.
// Submissions return a SyncPoint (a timeline value); waits and read-backs take one. A Device is used
// from one host thread at a time.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "vulkan/instance.hpp"
#include "vulkan/vk_owner.hpp"

namespace strata::vk {

struct SyncPoint {
  uint64_t value = 0;
};

class CommandBuffer {
 public:
  CommandBuffer() = default;
  CommandBuffer(VkDevice device, VkCommandPool pool);
  CommandBuffer(CommandBuffer&& other) noexcept;
  CommandBuffer& operator=(CommandBuffer&& other) noexcept;
  ~CommandBuffer();
  VkCommandBuffer get() const { return buffer_; }
  // Resets and begins recording a one-time-submit buffer.
  void begin();
  void end();

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer buffer_ = VK_NULL_HANDLE;
};

class Device {
 public:
  // `extensions`: device extensions beyond Strata's own (VK_KHR_swapchain for a viewer that presents).
  Device(const Instance& instance, std::size_t physical_device_index, std::vector<std::string> extensions = {});
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  VkDevice get() const { return device_; }
  VkPhysicalDevice physical() const { return physical_; }
  const std::string& name() const { return name_; }
  uint32_t compute_family() const { return compute_family_; }
  VkQueue compute_queue() const { return compute_queue_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }

  CommandBuffer allocate_command_buffer() const;
  // Submits on the compute queue; the returned point is reached when the work has finished.
  SyncPoint submit(const CommandBuffer& commands);
  // The same, also waiting for and signalling binary semaphores (a swapchain's acquire and present).
  SyncPoint submit(const CommandBuffer& commands, std::span<const VkSemaphoreSubmitInfo> waits,
                   std::span<const VkSemaphoreSubmitInfo> signals);
  void wait(SyncPoint point) const;
  // A memory type among type_bits with all of `required`; throws if there is none.
  uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const;

 private:
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  std::string name_;
  uint32_t compute_family_ = 0;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue compute_queue_ = VK_NULL_HANDLE;
  // Declared after device_: destroyed before it.
  Owned<VkCommandPool> command_pool_;
  Owned<VkSemaphore> timeline_;
  uint64_t last_submitted_ = 0;
};

}  // namespace strata::vk
