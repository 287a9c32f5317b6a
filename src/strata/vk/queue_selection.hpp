#pragma once
// Which queue uploads volume data, chosen in one place. GPUs have copy engines (queue families with
// transfer but neither graphics nor compute) that move data while the compute units render; a driver
// without one still lets uploads be ordered apart from rendering on a second queue. Lavapipe has one
// family with one queue, so there the compute queue does both.
#include <cstdint>
#include <span>
#include <string>

#include <vulkan/vulkan.h>

namespace strata::vk {

// In order of preference.
enum class TransferQueueKind {
  copy_engine,           // a transfer-only family
  other_family,          // a queue of another family (all families of a compute device can copy)
  second_compute_queue,  // queue 1 of the compute family
  compute_queue,         // the compute queue itself
};

std::string to_string(TransferQueueKind kind);

struct QueueChoice {
  uint32_t compute_family = 0;  // queue 0 of it renders
  uint32_t transfer_family = 0;
  uint32_t transfer_index = 0;  // within transfer_family
  TransferQueueKind kind = TransferQueueKind::compute_queue;
  bool separate_queue() const { return kind != TransferQueueKind::compute_queue; }
  bool separate_family() const { return transfer_family != compute_family; }
};

// The first family with compute renders. Uploads copy 3D images in z-slabs, so a transfer family must
// copy at texel granularity: a family whose minImageTransferGranularity is not (1, 1, 1) (0 means whole
// images only) is passed over. Throws std::runtime_error when no family has compute.
QueueChoice choose_queues(std::span<const VkQueueFamilyProperties> families);

}  // namespace strata::vk
