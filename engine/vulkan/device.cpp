#include "vulkan/device.hpp"

#include <stdexcept>

#include "vulkan/vk_check.hpp"

namespace strata::vk {
namespace {

uint32_t find_compute_family(const PhysicalDeviceInfo& info) {
  for (uint32_t i = 0; i < info.queue_families.size(); ++i)
    if (info.queue_families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return i;
  throw std::runtime_error(info.name + " has no compute queue");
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
  compute_family_ = find_compute_family(info);

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = compute_family_;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  features13.synchronization2 = VK_TRUE;
  features13.maintenance4 = VK_TRUE;  // SPIR-V 1.6 declares workgroup sizes with LocalSizeId
  VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &features13};
  features12.timelineSemaphore = VK_TRUE;
  VkDeviceCreateInfo create{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features12};
  create.queueCreateInfoCount = 1;
  create.pQueueCreateInfos = &queue;
  std::vector<const char*> extension_names;
  for (const std::string& name : extensions) extension_names.push_back(name.c_str());
  create.enabledExtensionCount = uint32_t(extension_names.size());
  create.ppEnabledExtensionNames = extension_names.data();
  STRATA_VK(vkCreateDevice(physical_, &create, nullptr, &device_));
  vkGetDeviceQueue(device_, compute_family_, 0, &compute_queue_);

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = compute_family_;
  VkCommandPool pool_handle = VK_NULL_HANDLE;
  STRATA_VK(vkCreateCommandPool(device_, &pool, nullptr, &pool_handle));
  command_pool_ = Owned<VkCommandPool>(device_, pool_handle);

  VkSemaphoreTypeCreateInfo timeline_type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
  timeline_type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
  VkSemaphoreCreateInfo semaphore{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &timeline_type};
  VkSemaphore timeline = VK_NULL_HANDLE;
  STRATA_VK(vkCreateSemaphore(device_, &semaphore, nullptr, &timeline));
  timeline_ = Owned<VkSemaphore>(device_, timeline);
}

Device::~Device() {
  // Nothing may be destroyed while the queue still uses it; this is the one device-wide wait and it is
  // never on the render path.
  if (device_ != VK_NULL_HANDLE) vkDeviceWaitIdle(device_);
  timeline_.reset();
  command_pool_.reset();
  vkDestroyDevice(device_, nullptr);
}

CommandBuffer Device::allocate_command_buffer() const { return CommandBuffer(device_, command_pool_.get()); }

SyncPoint Device::submit(const CommandBuffer& commands) { return submit(commands, {}, {}); }

SyncPoint Device::submit(const CommandBuffer& commands, std::span<const VkSemaphoreSubmitInfo> waits,
                         std::span<const VkSemaphoreSubmitInfo> signals) {
  VkSemaphoreSubmitInfo timeline{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  timeline.semaphore = timeline_.get();
  timeline.value = last_submitted_ + 1;
  timeline.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  std::vector<VkSemaphoreSubmitInfo> signal(signals.begin(), signals.end());
  signal.push_back(timeline);
  VkCommandBufferSubmitInfo buffer{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  buffer.commandBuffer = commands.get();
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.waitSemaphoreInfoCount = uint32_t(waits.size());
  submit.pWaitSemaphoreInfos = waits.data();
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &buffer;
  submit.signalSemaphoreInfoCount = uint32_t(signal.size());
  submit.pSignalSemaphoreInfos = signal.data();
  STRATA_VK(vkQueueSubmit2(compute_queue_, 1, &submit, VK_NULL_HANDLE));
  return SyncPoint{++last_submitted_};
}

void Device::wait(SyncPoint point) const {
  VkSemaphore semaphore = timeline_.get();
  VkSemaphoreWaitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
  wait.semaphoreCount = 1;
  wait.pSemaphores = &semaphore;
  wait.pValues = &point.value;
  STRATA_VK(vkWaitSemaphores(device_, &wait, UINT64_MAX));
}

uint32_t Device::memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const {
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i)
    if ((type_bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & required) == required) return i;
  throw std::runtime_error(name_ + ": no memory type with the required properties");
}

}  // namespace strata::vk
