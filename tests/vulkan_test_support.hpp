#pragma once
// Shared set-up for Vulkan tests: one instance with the validation layer and synchronization
// validation forced on, one logical device, and a fixture that fails a test on any validation message.
// There is no skip: without a Vulkan device (lavapipe in CI) these tests fail.
#include <gtest/gtest.h>

#include <strata/vk/device.hpp>
#include <strata/vk/instance.hpp>

namespace strata::testing {

vk::Instance& test_instance();
vk::Device& test_device();

class VulkanTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

 private:
  int messages_before_ = 0;
};

}  // namespace strata::testing
