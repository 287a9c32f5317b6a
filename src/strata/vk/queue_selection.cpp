#include "strata/vk/queue_selection.hpp"

#include <optional>
#include <stdexcept>

namespace strata::vk {
namespace {

bool copies_texels(const VkQueueFamilyProperties& family) {
  VkExtent3D g = family.minImageTransferGranularity;
  return family.queueCount > 0 && g.width == 1 && g.height == 1 && g.depth == 1;
}

// Graphics and compute families can always copy, whether or not they advertise VK_QUEUE_TRANSFER_BIT.
bool can_copy(const VkQueueFamilyProperties& family) {
  return (family.queueFlags & (VK_QUEUE_TRANSFER_BIT | VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) != 0;
}

std::optional<uint32_t> find_family(std::span<const VkQueueFamilyProperties> families, uint32_t compute,
                                    bool transfer_only) {
  for (uint32_t i = 0; i < families.size(); ++i) {
    if (i == compute || !copies_texels(families[i]) || !can_copy(families[i])) continue;
    bool only = (families[i].queueFlags & (VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT)) == 0;
    if (only == transfer_only) return i;
  }
  return std::nullopt;
}

}  // namespace

std::string to_string(TransferQueueKind kind) {
  switch (kind) {
    case TransferQueueKind::copy_engine: return "copy engine (transfer-only family)";
    case TransferQueueKind::other_family: return "queue of another family";
    case TransferQueueKind::second_compute_queue: return "second queue of the compute family";
    case TransferQueueKind::compute_queue: return "the compute queue itself";
  }
  return "unknown";
}

QueueChoice choose_queues(std::span<const VkQueueFamilyProperties> families) {
  QueueChoice choice;
  std::optional<uint32_t> compute;
  for (uint32_t i = 0; i < families.size() && !compute; ++i)
    if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && families[i].queueCount > 0) compute = i;
  if (!compute) throw std::runtime_error("no queue family with compute");
  choice.compute_family = choice.transfer_family = *compute;
  if (auto copy = find_family(families, *compute, true)) {
    choice.transfer_family = *copy;
    choice.kind = TransferQueueKind::copy_engine;
  } else if (auto other = find_family(families, *compute, false)) {
    choice.transfer_family = *other;
    choice.kind = TransferQueueKind::other_family;
  } else if (families[*compute].queueCount >= 2) {
    choice.transfer_index = 1;
    choice.kind = TransferQueueKind::second_compute_queue;
  }
  return choice;
}

}  // namespace strata::vk
