// A borrowed volume (borrow_volume) renders on the GPU exactly as the same voxels owned: one device,
// and sort-last over 1 and 4 logical devices, for every voxel type.
#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/partition/visibility_order.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/render/ray_caster.hpp>
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using BorrowedVolumeGpu = testing::VulkanTest;

Image one_device(const Scene& scene, const Volume& volume) {
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  return caster.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render);
}

Image devices(const Scene& scene, const Volume& volume, int count) {
  MultiDeviceOptions options;
  options.devices = count;
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  return testing::composited(renderer, scene, volume);
}

TEST_F(BorrowedVolumeGpu, RendersBitIdenticallyToTheSameVoxelsOwned) {
  for (VoxelType type : {VoxelType::uint8, VoxelType::int16, VoxelType::float32}) {
    Scene scene = testing::marschner_lobb_scene(32, 40);
    scene.volume.type = type;
    scene.render.ert_transmittance = 0.0;
    const Volume owned = make_volume(scene);
    const Volume borrowed =
        borrow_volume(owned.data.data(), owned.dims, owned.type, owned.spacing, owned.value_range);
    ASSERT_TRUE(borrowed.data.empty());
    EXPECT_TRUE(bit_identical(one_device(scene, owned), one_device(scene, borrowed))) << to_string(type);
    for (int count : {1, 4}) {
      const Image a = devices(scene, owned, count), b = devices(scene, borrowed, count);
      EXPECT_TRUE(bit_identical(a, b)) << to_string(type) << ", " << count << " devices";
      EXPECT_GT(testing::compare(a, Image(a.width, a.height)).max_abs, 0.05) << "an empty image proves nothing";
    }
  }
}

}  // namespace
}  // namespace strata
