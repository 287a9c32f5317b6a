#include "vulkan_test_support.hpp"

namespace strata::testing {

vk::Instance& test_instance() {
  static vk::Instance instance(vk::InstanceCreateInfo{.validation = true});
  return instance;
}

vk::Device& test_device() {
  static vk::Device device(test_instance(), 0);
  return device;
}

void VulkanTest::SetUp() {
  ASSERT_TRUE(test_instance().validation());
  ASSERT_FALSE(test_instance().physical_devices().empty()) << "no Vulkan device: install mesa-vulkan-drivers";
  messages_before_ = test_instance().validation_messages();
}

void VulkanTest::TearDown() {
  EXPECT_EQ(test_instance().validation_messages(), messages_before_)
      << "the validation layer reported messages during this test (printed above)";
}

}  // namespace strata::testing
