#include "vulkan_test_support.hpp"

#include <strata/composite/composite.hpp>
#include <strata/partition/visibility_order.hpp>

namespace strata::testing {

Image composited(MultiDeviceRenderer& renderer, const Scene& scene, const Volume& volume) {
  MultiDeviceFrame frame =
      renderer.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render);
  std::vector<const PartialImage*> ordered;
  for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
    ordered.push_back(&frame.partials[std::size_t(brick)]);
  return composite_front_to_back(ordered, scene.width, scene.height);
}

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
