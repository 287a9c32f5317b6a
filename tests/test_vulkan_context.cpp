#include <gtest/gtest.h>

#include <strata/vk/vk_check.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::VulkanTest;

TEST_F(VulkanTest, FindsADeviceWithAComputeQueueFamily) {
  const auto& devices = testing::test_instance().physical_devices();
  ASSERT_FALSE(devices.empty());
  bool compute = false;
  for (const auto& family : devices[0].queue_families) compute |= (family.queueFlags & VK_QUEUE_COMPUTE_BIT) != 0;
  EXPECT_TRUE(compute);
  EXPECT_FALSE(testing::test_device().name().empty());
}

TEST_F(VulkanTest, TimelineSubmissionsCompleteInOrder) {
  vk::Device& device = testing::test_device();
  vk::CommandBuffer a = device.allocate_command_buffer();
  vk::CommandBuffer b = device.allocate_command_buffer();
  a.begin();
  a.end();
  b.begin();
  b.end();
  vk::SyncPoint first = device.submit(a);
  vk::SyncPoint second = device.submit(b);
  EXPECT_LT(first.value, second.value);
  device.wait(second);
  device.wait(first);  // already reached: returns at once
}

TEST(VkCheck, ThrowsTypedErrorsThatNameTheCallAndResult) {
  auto lose_device = [] { return VK_ERROR_DEVICE_LOST; };
  try {
    STRATA_VK(lose_device());
    FAIL() << "no exception";
  } catch (const vk::DeviceLostError& e) {
    EXPECT_NE(std::string(e.what()).find("VK_ERROR_DEVICE_LOST"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lose_device()"), std::string::npos) << e.what();
  }
  EXPECT_THROW(STRATA_VK(VK_ERROR_OUT_OF_DEVICE_MEMORY), vk::OutOfDeviceMemoryError);
  EXPECT_THROW(STRATA_VK(VK_ERROR_INITIALIZATION_FAILED), vk::VulkanError);
  EXPECT_NO_THROW(STRATA_VK(VK_SUCCESS));
}

}  // namespace
}  // namespace strata
