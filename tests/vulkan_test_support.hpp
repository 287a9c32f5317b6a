#pragma once
// Shared set-up for Vulkan tests: one instance with the validation layer and synchronization
// validation forced on, one logical device, and a fixture that fails a test on any validation message.
// There is no skip: without a Vulkan device (lavapipe in CI) these tests fail.
#include <gtest/gtest.h>

#include <strata/vk/device.hpp>
#include <strata/vk/instance.hpp>
#include <strata/core/image.hpp>
#include <strata/core/scene.hpp>
#include <strata/render/multi_device_renderer.hpp>

namespace strata::testing {

// One frame of the scene's camera on `renderer`, its bricks composited by hand in visibility order:
// what the multi-device tests compare with one device and with the library's Renderer.
Image composited(MultiDeviceRenderer& renderer, const Scene& scene, const Volume& volume);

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
