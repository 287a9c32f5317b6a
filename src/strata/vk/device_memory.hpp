#pragma once
// Every VkDeviceMemory Strata allocates goes through DeviceMemory, and each one is recorded in its
// device's MemoryLedger: bytes allocated and freed, and the peak, by use. That is what makes
// --device-memory checkable: the budget is a plan (partition/residency.hpp), the ledger is what
// happened. The budget covers MemoryUse::volume, the brick slots' texels; everything else (occupancy
// grids, staging rings, transfer tables, output images, readback and compositing buffers) is
// MemoryUse::other, counted in the total but not budgeted (docs/performance.md).
//
// The ledger is thread-safe (an uploader thread grows its staging while the renderer allocates
// outputs). It counts the allocationSize asked of Vulkan, which is what the driver may give out.
#include <cstdint>
#include <mutex>

#include <vulkan/vulkan.h>

#include "strata/vk/vk_owner.hpp"

namespace strata::vk {

class Device;

enum class MemoryUse { volume, other };

struct MemoryTally {
  std::uint64_t current = 0;  // bytes allocated and not yet freed
  std::uint64_t peak = 0;     // the most `current` has been
  std::uint64_t allocations = 0;
};

// One device's counts since it was made (or adopted: Strata's own allocations only).
struct MemoryCounts {
  MemoryTally volume;
  MemoryTally total;  // volume and other together, its peak at one moment (not the sum of two peaks)
};

class MemoryLedger {
 public:
  void allocated(MemoryUse use, std::uint64_t bytes);
  void freed(MemoryUse use, std::uint64_t bytes);
  MemoryCounts counts() const;

 private:
  mutable std::mutex mutex_;
  MemoryCounts counts_;
};

// One allocation of device memory, freed (and recorded as freed) when the owner goes. Move-only.
class DeviceMemory {
 public:
  DeviceMemory() = default;
  DeviceMemory(const Device& device, VkMemoryRequirements needs, VkMemoryPropertyFlags flags, MemoryUse use);
  DeviceMemory(DeviceMemory&& other) noexcept;
  DeviceMemory& operator=(DeviceMemory&& other) noexcept;
  DeviceMemory(const DeviceMemory&) = delete;
  DeviceMemory& operator=(const DeviceMemory&) = delete;
  ~DeviceMemory() { reset(); }

  VkDeviceMemory get() const { return memory_.get(); }
  void reset();

 private:
  Owned<VkDeviceMemory> memory_;
  MemoryLedger* ledger_ = nullptr;
  MemoryUse use_ = MemoryUse::other;
  std::uint64_t bytes_ = 0;
};

}  // namespace strata::vk
