// Gradient shading: the GPU against the CPU reference (both shade with shaders/shading.h), bricks
// (two ghost layers) against one device, and skipping still lossless with shading on.
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/reference/reference_renderer.hpp>
#include "test_scenes.hpp"
#include <strata/partition/visibility_order.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::compare;
using Shading = testing::VulkanTest;

Scene shaded_scene(int dims, int size) {
  Scene scene = testing::marschner_lobb_scene(dims, size);
  scene.render.shading = true;
  scene.render.lighting = {0.25, 0.75, 0.4, 16.0};
  return scene;
}

// Measured on lavapipe (Mesa 22.3.6): what is left is float filtering of the six gradient fetches
// and the 4096-texel table, as without shading (GpuVsReference: 3.7e-5 / 1.1e-6).
TEST_F(Shading, GpuMatchesTheReferenceOnTheSameLattice) {
  Scene scene = shaded_scene(64, 96);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  Image gpu = caster.render(rays, scene.width, scene.height, scene.render);
  Image same = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
  RenderSettings unlit = scene.render;
  unlit.shading = false;
  Image flat = caster.render(rays, scene.width, scene.height, unlit);
  testing::ImageDifference d = compare(gpu, same), lit_vs_unlit = compare(gpu, flat);
  std::printf("shaded GPU vs reference: max %.3g rmse %.3g; shaded vs unlit: max %.3g\n", d.max_abs, d.rmse,
              lit_vs_unlit.max_abs);
  EXPECT_LT(d.max_abs, 2e-4);  // measured 3.7e-5
  EXPECT_LT(d.rmse, 1e-5);     // measured 1.3e-6
  EXPECT_GT(lit_vs_unlit.max_abs, 0.05) << "shading should change the image";
}

TEST_F(Shading, BricksEqualOneDevice) {
  Scene scene = shaded_scene(40, 48);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  Image single = caster.render(rays, scene.width, scene.height, scene.render);
  for (int devices : {2, 5}) {
    MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {devices, 1, {}});
    MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
    std::vector<const PartialImage*> ordered;
    for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
      ordered.push_back(&frame.partials[std::size_t(brick)]);
    double error = compare(composite_front_to_back(ordered, scene.width, scene.height), single).max_abs;
    std::printf("shaded, %d bricks vs one device: max %.3g\n", devices, error);
    EXPECT_LE(error, 1e-5) << devices << " devices";
  }
}

TEST_F(Shading, SkippingStaysBitIdentical) {
  Scene scene = shaded_scene(64, 96);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  RenderSettings off = scene.render;
  off.skipping = false;
  Image with = caster.render(rays, scene.width, scene.height, scene.render);
  Image without = caster.render(rays, scene.width, scene.height, off);
  EXPECT_TRUE(bit_identical(with, without));
}

}  // namespace
}  // namespace strata
