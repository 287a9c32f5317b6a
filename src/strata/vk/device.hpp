#pragma once
// One logical device with its compute queue and its transfer queue (vulkan/queue_selection.hpp), a
// command pool and a timeline semaphore for each. Submissions return a SyncPoint (a value on one of the
// two timelines); a submission can wait for points of either, on the device, so uploads and renders are
// ordered without the host waiting. Submitting is thread-safe (an uploader thread may feed the transfer
// queue while another renders); everything else is used from one host thread at a time.
//
// Or an application's VkDevice, adopted (DeviceAdoptInfo): Strata then creates on it only its command
// pools and its two timeline semaphores, and destroys only those (after waiting for its own
// submissions, not for the whole device). Throws vk::VulkanError from Vulkan; std::runtime_error
// when a created device's GPU lacks Vulkan 1.3; std::invalid_argument naming what an adopted device
// gets wrong that can be checked.
#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "strata/vk/device_memory.hpp"
#include "strata/vk/instance.hpp"
#include "strata/vk/queue_selection.hpp"
#include "strata/vk/vk_owner.hpp"

namespace strata::vk {

enum class QueueRole { compute, transfer };

// A value of one queue's timeline; value 0 is reached from the start.
struct SyncPoint {
  uint64_t value = 0;
  QueueRole queue = QueueRole::compute;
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

// The size of a physical device's largest device-local heap, in bytes: the default volume budget.
VkDeviceSize device_local_bytes(VkPhysicalDevice physical);

// An application's device for Strata to use. Requirements on it, most of which Vulkan cannot check
// (vkGetPhysicalDeviceFeatures2 says what the GPU supports, not what the application enabled):
//  - created from the adopted vk::Instance's VkInstance, on `physical`, whose apiVersion is 1.3 or
//    later (checked);
//  - with the features timelineSemaphore (Vulkan 1.2), synchronization2 and maintenance4 (Vulkan 1.3)
//    enabled (not checkable: using a device without them is undefined, and the validation layer
//    reports it);
//  - queue `compute_index` of `compute_family` created, that family having VK_QUEUE_COMPUTE_BIT
//    (checked: flags and the family's queue count; whether the application created that many queues
//    is not checkable);
//  - optionally a transfer queue for uploads (`transfer_family`/`transfer_index`; without one the
//    compute queue uploads too), whose family copies at texel granularity, minImageTransferGranularity
//    (1, 1, 1) (checked);
//  - alive until the vk::Device and everything made on it (renderers) are gone.
// A VkQueue must not be used by two threads at once. A queue the application also submits to (or
// presents on) needs the application's mutex here, which the application locks around its own
// vkQueueSubmit*/vkQueuePresentKHR/vkQueueWaitIdle on that queue and Strata locks around its own;
// with no mutex given, the application must not use that queue while Strata may (while a Renderer
// on the device exists and renders or uploads).
struct DeviceAdoptInfo {
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  uint32_t compute_family = 0;
  uint32_t compute_index = 0;
  std::optional<uint32_t> transfer_family;  // none: the compute queue uploads too
  uint32_t transfer_index = 0;
  std::mutex* compute_queue_mutex = nullptr;   // the application's, for a queue it shares
  std::mutex* transfer_queue_mutex = nullptr;  // likewise (unused when the transfer queue is the compute queue)
};

// A command pool of `family`, resettable buffers: for work recorded on a thread of its own (a pool is
// used by one thread at a time). Throws VulkanError.
Owned<VkCommandPool> make_command_pool(VkDevice device, uint32_t family);

class Device {
 public:
  // `extensions`: device extensions beyond Strata's own (VK_KHR_swapchain for a viewer that presents).
  Device(const Instance& instance, std::size_t physical_device_index, std::vector<std::string> extensions = {});
  // Adopts the application's device (see DeviceAdoptInfo); `instance` must be the one it was made from.
  Device(const Instance& instance, const DeviceAdoptInfo& adopt);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  VkDevice get() const { return device_; }
  VkPhysicalDevice physical() const { return physical_; }
  // The VkDevice is the application's: Strata destroys only its own pools and semaphores on it.
  bool adopted() const { return adopted_; }
  const std::string& name() const { return name_; }
  uint32_t compute_family() const { return queues_.compute_family; }
  VkQueue compute_queue() const { return compute_queue_; }
  const QueueChoice& queues() const { return queues_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
  // The size of the largest device-local heap, in bytes.
  VkDeviceSize device_local_bytes() const;

  CommandBuffer allocate_command_buffer() const;
  CommandBuffer allocate_transfer_command_buffer() const;
  // Submits on the compute queue after every point of `after` is reached; the returned point is
  // reached when the work has finished.
  SyncPoint submit(const CommandBuffer& commands, std::span<const SyncPoint> after = {});
  // The same on the transfer queue.
  SyncPoint submit_transfer(const CommandBuffer& commands, std::span<const SyncPoint> after = {});
  // Compute, also waiting for and signalling binary semaphores (a swapchain's acquire and present).
  SyncPoint submit(const CommandBuffer& commands, std::span<const VkSemaphoreSubmitInfo> waits,
                   std::span<const VkSemaphoreSubmitInfo> signals);
  void wait(SyncPoint point) const;
  // Presenting uses the compute queue too, so it takes the same lock as submitting to it (for an
  // adopted device given one, the application's mutex).
  std::mutex& compute_queue_mutex() { return *compute_mutex_; }
  // A memory type among type_bits with all of `required`; throws if there is none.
  uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const;
  // What Strata has allocated on this device (device_memory.hpp); thread-safe.
  MemoryLedger& memory_ledger() const { return ledger_; }
  MemoryCounts memory_counts() const { return ledger_.counts(); }

 private:
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  // Written through const Devices: allocating (Buffer, Image) takes a const Device. Outlives every
  // DeviceMemory made on the device, as the device does.
  mutable MemoryLedger ledger_;
  std::string name_;
  QueueChoice queues_;
  VkDevice device_ = VK_NULL_HANDLE;
  bool adopted_ = false;
  VkQueue compute_queue_ = VK_NULL_HANDLE;
  VkQueue transfer_queue_ = VK_NULL_HANDLE;  // may be compute_queue_ itself
  // Declared after device_: destroyed before it.
  Owned<VkCommandPool> command_pool_;
  Owned<VkCommandPool> transfer_pool_;
  struct Timeline {
    Owned<VkSemaphore> semaphore;
    uint64_t last_submitted = 0;
  };
  Timeline timelines_[2];  // by QueueRole
  // A VkQueue must not be used by two threads at once; when both roles share one queue they share
  // the compute lock. An adopted device may lock the application's mutexes instead.
  std::mutex compute_lock_, transfer_lock_;
  std::mutex* compute_mutex_ = &compute_lock_;
  std::mutex* transfer_mutex_ = &transfer_lock_;
  std::mutex& lock_for(QueueRole role) {
    return role == QueueRole::transfer && queues_.separate_queue() ? *transfer_mutex_ : *compute_mutex_;
  }
  void create_own_objects();
  SyncPoint submit_on(QueueRole role, const CommandBuffer& commands, std::span<const SyncPoint> after,
                      std::span<const VkSemaphoreSubmitInfo> waits, std::span<const VkSemaphoreSubmitInfo> signals);
  VkSemaphore semaphore(QueueRole role) const { return timelines_[int(role)].semaphore.get(); }
};

}  // namespace strata::vk
