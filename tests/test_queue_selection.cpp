// The transfer queue's fallback chain, on the queue families of drivers Strata meets.
#include <gtest/gtest.h>

#include <vector>

#include <strata/vk/queue_selection.hpp>

namespace strata::vk {
namespace {

VkQueueFamilyProperties family(VkQueueFlags flags, uint32_t count, VkExtent3D granularity = {1, 1, 1}) {
  VkQueueFamilyProperties f{};
  f.queueFlags = flags;
  f.queueCount = count;
  f.minImageTransferGranularity = granularity;
  return f;
}

constexpr VkQueueFlags kAll = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT | VK_QUEUE_TRANSFER_BIT;
constexpr VkQueueFlags kCompute = VK_QUEUE_COMPUTE_BIT | VK_QUEUE_TRANSFER_BIT;

TEST(QueueSelection, PrefersACopyEngine) {
  // An NVIDIA-like device: a general family, a transfer-only family, an async-compute family.
  std::vector<VkQueueFamilyProperties> families = {family(kAll, 16), family(VK_QUEUE_TRANSFER_BIT, 2),
                                                   family(kCompute, 8)};
  QueueChoice q = choose_queues(families);
  EXPECT_EQ(q.compute_family, 0u);
  EXPECT_EQ(q.transfer_family, 1u);
  EXPECT_EQ(q.kind, TransferQueueKind::copy_engine);
  EXPECT_TRUE(q.separate_family());
}

TEST(QueueSelection, ThenAQueueOfAnotherFamily) {
  std::vector<VkQueueFamilyProperties> families = {family(kAll, 1), family(kCompute, 4)};
  QueueChoice q = choose_queues(families);
  EXPECT_EQ(q.transfer_family, 1u);
  EXPECT_EQ(q.kind, TransferQueueKind::other_family);
}

TEST(QueueSelection, PassesOverACopyEngineThatCopiesOnlyWholeImages) {
  std::vector<VkQueueFamilyProperties> families = {family(kAll, 2), family(VK_QUEUE_TRANSFER_BIT, 1, {0, 0, 0})};
  QueueChoice q = choose_queues(families);
  EXPECT_EQ(q.kind, TransferQueueKind::second_compute_queue);
  EXPECT_EQ(q.transfer_family, 0u);
  EXPECT_EQ(q.transfer_index, 1u);
  EXPECT_FALSE(q.separate_family());
  EXPECT_TRUE(q.separate_queue());
}

TEST(QueueSelection, ElseTheComputeQueueItselfAsOnLavapipe) {
  std::vector<VkQueueFamilyProperties> families = {family(kAll, 1)};
  QueueChoice q = choose_queues(families);
  EXPECT_EQ(q.kind, TransferQueueKind::compute_queue);
  EXPECT_FALSE(q.separate_queue());
}

TEST(QueueSelection, ComputeIsRequired) {
  std::vector<VkQueueFamilyProperties> families = {family(VK_QUEUE_GRAPHICS_BIT, 1)};
  EXPECT_THROW(choose_queues(families), std::runtime_error);
}

}  // namespace
}  // namespace strata::vk
