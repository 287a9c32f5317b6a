#include "strata/vk/device_memory.hpp"

#include <algorithm>
#include <utility>

#include "strata/vk/device.hpp"
#include "strata/vk/vk_check.hpp"

namespace strata::vk {
namespace {

void add(MemoryTally& tally, std::uint64_t bytes) {
  tally.current += bytes;
  tally.peak = std::max(tally.peak, tally.current);
  ++tally.allocations;
}

}  // namespace

void MemoryLedger::allocated(MemoryUse use, std::uint64_t bytes) {
  std::lock_guard lock(mutex_);
  if (use == MemoryUse::volume) add(counts_.volume, bytes);
  add(counts_.total, bytes);
}

void MemoryLedger::freed(MemoryUse use, std::uint64_t bytes) {
  std::lock_guard lock(mutex_);
  if (use == MemoryUse::volume) counts_.volume.current -= bytes;
  counts_.total.current -= bytes;
}

MemoryCounts MemoryLedger::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

DeviceMemory::DeviceMemory(const Device& device, VkMemoryRequirements needs, VkMemoryPropertyFlags flags,
                           MemoryUse use)
    : ledger_(&device.memory_ledger()), use_(use), bytes_(needs.size) {
  VkMemoryAllocateInfo allocate{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  allocate.allocationSize = needs.size;
  allocate.memoryTypeIndex = device.memory_type(needs.memoryTypeBits, flags);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  STRATA_VK(vkAllocateMemory(device.get(), &allocate, nullptr, &memory));
  memory_ = Owned<VkDeviceMemory>(device.get(), memory);
  ledger_->allocated(use_, bytes_);  // only once Vulkan has given it: a refused allocation is not counted
}

DeviceMemory::DeviceMemory(DeviceMemory&& other) noexcept
    : memory_(std::move(other.memory_)),
      ledger_(std::exchange(other.ledger_, nullptr)),
      use_(other.use_),
      bytes_(std::exchange(other.bytes_, 0)) {}

DeviceMemory& DeviceMemory::operator=(DeviceMemory&& other) noexcept {
  if (this != &other) {
    reset();
    memory_ = std::move(other.memory_);
    ledger_ = std::exchange(other.ledger_, nullptr);
    use_ = other.use_;
    bytes_ = std::exchange(other.bytes_, 0);
  }
  return *this;
}

void DeviceMemory::reset() {
  if (!memory_) return;
  memory_.reset();
  ledger_->freed(use_, bytes_);
  ledger_ = nullptr;
  bytes_ = 0;
}

}  // namespace strata::vk
