#include "strata/vk/device.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "strata/vk/vk_check.hpp"

namespace strata::vk {
Owned<VkCommandPool> make_command_pool(VkDevice device, uint32_t family) {
  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = family;
  VkCommandPool handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateCommandPool(device, &pool, nullptr, &handle));
  return Owned<VkCommandPool>(device, handle);
}

namespace {

Owned<VkSemaphore> make_timeline(VkDevice device) {
  VkSemaphoreTypeCreateInfo timeline_type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
  timeline_type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
  VkSemaphoreCreateInfo semaphore{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &timeline_type};
  VkSemaphore handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateSemaphore(device, &semaphore, nullptr, &handle));
  return Owned<VkSemaphore>(device, handle);
}

// The queues the application named, checked against its families' flags and counts, and classified
// as choose_queues would (the kind says whether uploads have a queue, or a family, of their own).
QueueChoice adopted_queues(std::span<const VkQueueFamilyProperties> families, const DeviceAdoptInfo& adopt) {
  auto family = [&](uint32_t index, uint32_t queue, const char* role) -> const VkQueueFamilyProperties& {
    if (index >= families.size())
      throw std::invalid_argument(std::string("adopted Vulkan device: the ") + role + " queue family " +
                                  std::to_string(index) + " does not exist (the GPU has " +
                                  std::to_string(families.size()) + ")");
    if (queue >= families[index].queueCount)
      throw std::invalid_argument(std::string("adopted Vulkan device: the ") + role + " queue index " +
                                  std::to_string(queue) + " is past family " + std::to_string(index) + "'s " +
                                  std::to_string(families[index].queueCount) + " queues");
    return families[index];
  };
  const VkQueueFamilyProperties& compute = family(adopt.compute_family, adopt.compute_index, "compute");
  if (!(compute.queueFlags & VK_QUEUE_COMPUTE_BIT))
    throw std::invalid_argument("adopted Vulkan device: queue family " + std::to_string(adopt.compute_family) +
                                " has no compute (" + queue_flags_to_string(compute.queueFlags) + ")");
  QueueChoice choice;
  choice.compute_family = adopt.compute_family;
  choice.transfer_family = adopt.transfer_family.value_or(adopt.compute_family);
  choice.transfer_index = adopt.transfer_family ? adopt.transfer_index : adopt.compute_index;
  if (!adopt.transfer_family) return choice;  // kind: compute_queue
  const VkQueueFamilyProperties& transfer = family(choice.transfer_family, choice.transfer_index, "transfer");
  const VkExtent3D g = transfer.minImageTransferGranularity;
  if (g.width != 1 || g.height != 1 || g.depth != 1)
    throw std::invalid_argument("adopted Vulkan device: queue family " + std::to_string(choice.transfer_family) +
                                " copies images only in blocks of " + std::to_string(g.width) + "x" +
                                std::to_string(g.height) + "x" + std::to_string(g.depth) +
                                " texels; uploads need (1, 1, 1)");
  if (choice.separate_family())
    choice.kind = transfer.queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT) ? TransferQueueKind::other_family
                                                                                     : TransferQueueKind::copy_engine;
  else if (choice.transfer_index != adopt.compute_index)
    choice.kind = TransferQueueKind::second_compute_queue;
  return choice;
}

}  // namespace

CommandBuffer::CommandBuffer(VkDevice device, VkCommandPool pool) : device_(device), pool_(pool) {
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = pool;
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  STRATA_VK(vkAllocateCommandBuffers(device, &allocate, &buffer_));
}

CommandBuffer::CommandBuffer(CommandBuffer&& other) noexcept
    : device_(other.device_), pool_(other.pool_), buffer_(std::exchange(other.buffer_, VK_NULL_HANDLE)) {}

CommandBuffer& CommandBuffer::operator=(CommandBuffer&& other) noexcept {
  if (this != &other) {
    this->~CommandBuffer();
    device_ = other.device_;
    pool_ = other.pool_;
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
  }
  return *this;
}

CommandBuffer::~CommandBuffer() {
  if (buffer_ != VK_NULL_HANDLE) vkFreeCommandBuffers(device_, pool_, 1, &buffer_);
  buffer_ = VK_NULL_HANDLE;
}

void CommandBuffer::begin() {
  STRATA_VK(vkResetCommandBuffer(buffer_, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  STRATA_VK(vkBeginCommandBuffer(buffer_, &begin));
}

void CommandBuffer::end() { STRATA_VK(vkEndCommandBuffer(buffer_)); }

Device::Device(const Instance& instance, std::size_t physical_device_index, std::vector<std::string> extensions) {
  const auto& devices = instance.physical_devices();
  if (devices.empty())
    throw std::runtime_error("no Vulkan device found (on Debian, install mesa-vulkan-drivers for lavapipe)");
  const PhysicalDeviceInfo& info = devices.at(physical_device_index % devices.size());
  physical_ = info.handle;
  name_ = info.name;
  vkGetPhysicalDeviceProperties(physical_, &properties_);
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  if (properties_.apiVersion < VK_API_VERSION_1_3)
    throw std::runtime_error(name_ + " supports Vulkan " + info.api_version + "; Strata needs 1.3");
  queues_ = choose_queues(info.queue_families);

  // One or two queue create infos: a family may appear only once, with all its queues.
  const float priorities[2] = {1.0f, 1.0f};
  VkDeviceQueueCreateInfo queues[2] = {{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO},
                                       {VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO}};
  queues[0].queueFamilyIndex = queues_.compute_family;
  queues[0].queueCount = queues_.kind == TransferQueueKind::second_compute_queue ? 2 : 1;
  queues[0].pQueuePriorities = priorities;
  queues[1].queueFamilyIndex = queues_.transfer_family;
  queues[1].queueCount = 1;
  queues[1].pQueuePriorities = priorities;
  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  features13.synchronization2 = VK_TRUE;
  features13.maintenance4 = VK_TRUE;  // SPIR-V 1.6 declares workgroup sizes with LocalSizeId
  VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &features13};
  features12.timelineSemaphore = VK_TRUE;
  VkDeviceCreateInfo create{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features12};
  create.queueCreateInfoCount = queues_.separate_family() ? 2 : 1;
  create.pQueueCreateInfos = queues;
  std::vector<const char*> extension_names;
  for (const std::string& name : extensions) extension_names.push_back(name.c_str());
  create.enabledExtensionCount = uint32_t(extension_names.size());
  create.ppEnabledExtensionNames = extension_names.data();
  STRATA_VK(vkCreateDevice(physical_, &create, nullptr, &device_));
  vkGetDeviceQueue(device_, queues_.compute_family, 0, &compute_queue_);
  vkGetDeviceQueue(device_, queues_.transfer_family, queues_.transfer_index, &transfer_queue_);
  create_own_objects();
}

Device::Device(const Instance& instance, const DeviceAdoptInfo& adopt)
    : physical_(adopt.physical), device_(adopt.device), adopted_(true) {
  if (physical_ == VK_NULL_HANDLE || device_ == VK_NULL_HANDLE)
    throw std::invalid_argument("adopted Vulkan device: the physical device or device handle is null");
  const auto& devices = instance.physical_devices();
  auto info = std::find_if(devices.begin(), devices.end(), [&](const auto& d) { return d.handle == physical_; });
  if (info == devices.end())
    throw std::invalid_argument("adopted Vulkan device: its physical device is not one of the instance's");
  name_ = info->name;
  vkGetPhysicalDeviceProperties(physical_, &properties_);
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  if (properties_.apiVersion < VK_API_VERSION_1_3)
    throw std::invalid_argument("adopted Vulkan device: " + name_ + " supports Vulkan " + info->api_version +
                                "; Strata needs 1.3");
  queues_ = adopted_queues(info->queue_families, adopt);
  if (adopt.compute_queue_mutex) compute_mutex_ = adopt.compute_queue_mutex;
  if (adopt.transfer_queue_mutex) transfer_mutex_ = adopt.transfer_queue_mutex;
  vkGetDeviceQueue(device_, queues_.compute_family, adopt.compute_index, &compute_queue_);
  vkGetDeviceQueue(device_, queues_.transfer_family, queues_.transfer_index, &transfer_queue_);
  create_own_objects();
}

void Device::create_own_objects() {
  command_pool_ = make_command_pool(device_, queues_.compute_family);
  transfer_pool_ = make_command_pool(device_, queues_.transfer_family);
  for (Timeline& timeline : timelines_) timeline.semaphore = make_timeline(device_);
}

Device::~Device() {
  // Nothing may be destroyed while the queue still uses it; this is the one device-wide wait and it is
  // never on the render path. On an adopted device only Strata's own submissions are waited for: a
  // device-wide wait would need every queue of the application's locked.
  if (adopted_) {
    try {
      for (QueueRole role : {QueueRole::compute, QueueRole::transfer})
        wait(SyncPoint{timelines_[int(role)].last_submitted, role});
    } catch (const VulkanError&) {
      // A lost device runs nothing more: there is nothing left to wait for.
    }
  } else if (device_ != VK_NULL_HANDLE) {
    vkDeviceWaitIdle(device_);
  }
  for (Timeline& timeline : timelines_) timeline.semaphore.reset();
  transfer_pool_.reset();
  command_pool_.reset();
  if (!adopted_) vkDestroyDevice(device_, nullptr);
}

CommandBuffer Device::allocate_command_buffer() const { return CommandBuffer(device_, command_pool_.get()); }

CommandBuffer Device::allocate_transfer_command_buffer() const {
  return CommandBuffer(device_, transfer_pool_.get());
}

SyncPoint Device::submit(const CommandBuffer& commands, std::span<const SyncPoint> after) {
  return submit_on(QueueRole::compute, commands, after, {}, {});
}

SyncPoint Device::submit_transfer(const CommandBuffer& commands, std::span<const SyncPoint> after) {
  return submit_on(QueueRole::transfer, commands, after, {}, {});
}

SyncPoint Device::submit(const CommandBuffer& commands, std::span<const VkSemaphoreSubmitInfo> waits,
                         std::span<const VkSemaphoreSubmitInfo> signals) {
  return submit_on(QueueRole::compute, commands, {}, waits, signals);
}

SyncPoint Device::submit_on(QueueRole role, const CommandBuffer& commands, std::span<const SyncPoint> after,
                            std::span<const VkSemaphoreSubmitInfo> waits,
                            std::span<const VkSemaphoreSubmitInfo> signals) {
  std::vector<VkSemaphoreSubmitInfo> wait(waits.begin(), waits.end());
  for (SyncPoint point : after) {
    if (point.value == 0) continue;
    VkSemaphoreSubmitInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    info.semaphore = semaphore(point.queue);
    info.value = point.value;
    info.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    wait.push_back(info);
  }
  std::lock_guard lock(lock_for(role));
  Timeline& timeline = timelines_[int(role)];
  VkSemaphoreSubmitInfo signal_timeline{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal_timeline.semaphore = timeline.semaphore.get();
  signal_timeline.value = timeline.last_submitted + 1;
  signal_timeline.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  std::vector<VkSemaphoreSubmitInfo> signal(signals.begin(), signals.end());
  signal.push_back(signal_timeline);
  VkCommandBufferSubmitInfo buffer{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  buffer.commandBuffer = commands.get();
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.waitSemaphoreInfoCount = uint32_t(wait.size());
  submit.pWaitSemaphoreInfos = wait.data();
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &buffer;
  submit.signalSemaphoreInfoCount = uint32_t(signal.size());
  submit.pSignalSemaphoreInfos = signal.data();
  VkQueue queue = role == QueueRole::transfer ? transfer_queue_ : compute_queue_;
  STRATA_VK(vkQueueSubmit2(queue, 1, &submit, VK_NULL_HANDLE));
  return SyncPoint{++timeline.last_submitted, role};
}

void Device::wait(SyncPoint point) const {
  if (point.value == 0) return;
  VkSemaphore handle = semaphore(point.queue);
  VkSemaphoreWaitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
  wait.semaphoreCount = 1;
  wait.pSemaphores = &handle;
  wait.pValues = &point.value;
  STRATA_VK(vkWaitSemaphores(device_, &wait, UINT64_MAX));
}

VkDeviceSize device_local_bytes(VkPhysicalDevice physical) {
  VkPhysicalDeviceMemoryProperties memory{};
  vkGetPhysicalDeviceMemoryProperties(physical, &memory);
  VkDeviceSize largest = 0;
  for (uint32_t i = 0; i < memory.memoryHeapCount; ++i)
    if (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) largest = std::max(largest, memory.memoryHeaps[i].size);
  return largest;
}

VkDeviceSize Device::device_local_bytes() const { return vk::device_local_bytes(physical_); }

uint32_t Device::memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const {
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & required) == required) return i;
  throw std::runtime_error(name_ + ": no memory type with the required properties");
}

}  // namespace strata::vk
