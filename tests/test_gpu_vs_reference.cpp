// The GPU ray caster against the double-precision CPU reference. Two comparisons per scene:
//  - on the same lattice (same step, same early termination): what is left is float arithmetic, the
//    GPU's texture filtering and the 4096-texel transfer-function table, so the bound is tight;
//  - against the converged reference (step / 8 or finer): the scene step's own discretization error,
//    the number that speed is weighed against.
// The bounds are the measured values on lavapipe with some headroom; docs/optics.md lists them.
#include <cstdio>

#include <gtest/gtest.h>

#include <strata/reference/reference_renderer.hpp>
#include "test_scenes.hpp"
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::compare;
using testing::ImageDifference;

struct Comparison {
  ImageDifference same_lattice;
  ImageDifference converged;
};

Comparison compare_with_reference(const Scene& scene) {
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  Image gpu = caster.render(rays, scene.width, scene.height, scene.render);
  Image same = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
  Image truth = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                 converged_settings(volume, scene.render));
  Comparison c{compare(gpu, same), compare(gpu, truth)};
  std::printf("same lattice: max %.3g rmse %.3g; converged: max %.3g rmse %.3g\n", c.same_lattice.max_abs,
              c.same_lattice.rmse, c.converged.max_abs, c.converged.rmse);
  return c;
}

using GpuVsReference = testing::VulkanTest;

// Measured on lavapipe (Mesa 22.3). 8-bit volumes are stored as R16 (see VolumeStorage), so every
// format is filtered in float and agrees with the reference to about 1e-4 on the same lattice; with R8,
// lavapipe's 8-bit filter weights made that 9e-3.
TEST_F(GpuVsReference, MarschnerLobb) {
  Comparison c = compare_with_reference(testing::marschner_lobb_scene(64, 96));
  EXPECT_LT(c.same_lattice.max_abs, 2e-4);  // measured 3.7e-5
  EXPECT_LT(c.same_lattice.rmse, 1e-5);     // measured 1.1e-6
  EXPECT_LT(c.converged.max_abs, 2e-2);     // measured 9.2e-3
  EXPECT_LT(c.converged.rmse, 1e-3);        // measured 5.5e-4
}

TEST_F(GpuVsReference, DefaultScene) {
  Scene scene = default_scene();
  scene.width = scene.height = 128;
  Comparison c = compare_with_reference(scene);
  EXPECT_LT(c.same_lattice.max_abs, 5e-4);  // measured 1.2e-4
  EXPECT_LT(c.same_lattice.rmse, 1e-5);     // measured 2.0e-6
  EXPECT_LT(c.converged.max_abs, 2e-2);     // measured 8.4e-3
  EXPECT_LT(c.converged.rmse, 1e-3);        // measured 5.3e-4
}

// A voxelized sphere has no exact chord (trilinear filtering blurs its edge over a voxel), so the
// reference is its ground truth. Dense inside, empty outside: hard edges stress the lattice.
TEST_F(GpuVsReference, VoxelizedSphere) {
  Scene scene = testing::constant_box_scene({0.9, 0.8, 0.3}, 1.0, 48);
  scene.volume.generator = Generator::sphere;
  scene.volume.value_inside = 1.0;
  scene.volume.value_outside = 0.0;
  scene.volume.radius = 0.7;
  scene.volume.type = VoxelType::float32;
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.0), 0.0}, {1.0, glm::dvec3(0.9, 0.8, 0.3), 4.0}});
  scene.camera.eye = {2.2, -2.9, 1.4};
  scene.render.step = 0.02;
  Comparison c = compare_with_reference(scene);
  EXPECT_LT(c.same_lattice.max_abs, 3e-5);  // measured 3.2e-6
  EXPECT_LT(c.same_lattice.rmse, 2e-6);     // measured 2.4e-7
  EXPECT_LT(c.converged.max_abs, 1.5e-2);   // measured 5.2e-3
  EXPECT_LT(c.converged.rmse, 1.5e-3);      // measured 3.7e-4
}

// A transfer-function feature narrower than a hundredth of the value range, like the CT head's bone
// threshold (0.0023 wide in v): the table must resolve it (transfer_table_size), or its kinks are cut
// off across a texel and the GPU differs from the reference on its own lattice far more than float
// arithmetic explains. With a 4096-texel table this measured max 4.7e-3, RMSE 1.8e-4; with the
// 16384 texels transfer_table_size gives it, max 9.0e-4, RMSE 2.1e-5.
TEST_F(GpuVsReference, NarrowTransferFunctionFeatureOnItsOwnLattice) {
  Scene scene = testing::marschner_lobb_scene(48, 64);
  scene.volume.type = VoxelType::uint16;
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.0), 0.0},
                                              {0.49389, glm::dvec3(0.0), 0.0},
                                              {0.49695, glm::dvec3(0.85, 0.58, 0.45), 20.0},
                                              {0.49924, glm::dvec3(0.6, 0.35, 0.25), 0.0},
                                              {0.50839, glm::dvec3(0.6, 0.35, 0.25), 0.0},
                                              {0.51221, glm::dvec3(0.95, 0.85, 0.65), 35.0},
                                              {1.0, glm::dvec3(1.0), 80.0}});
  scene.render.step = 0.25 * 2.0 / 48;
  Comparison c = compare_with_reference(scene);
  EXPECT_LT(c.same_lattice.max_abs, 2e-3);
  EXPECT_LT(c.same_lattice.rmse, 5e-5);
}

TEST_F(GpuVsReference, Int8SixteenBitAndFloatVolumesAreFilteredInFloat) {
  for (VoxelType type : {VoxelType::int8, VoxelType::uint16, VoxelType::int16, VoxelType::float32}) {
    Scene scene = testing::marschner_lobb_scene(32, 48);
    scene.volume.type = type;
    Comparison c = compare_with_reference(scene);
    EXPECT_LT(c.same_lattice.max_abs, 2e-4) << to_string(type);  // measured 5.5e-5
    EXPECT_LT(c.same_lattice.rmse, 1e-5) << to_string(type);     // measured 1.5e-6
    EXPECT_LT(c.converged.rmse, 2.5e-3) << to_string(type);      // measured 1.2e-3
  }
}

// A window on integer data (a CT's range in HU) reaches the shader as the texture's value map.
TEST_F(GpuVsReference, AnIntegerWindowMapsAsTheReferenceMapsIt) {
  Scene scene = testing::marschner_lobb_scene(32, 48);
  scene.volume.type = VoxelType::int16;
  scene.volume.range = glm::dvec2(-12000.0, 20000.0);
  Comparison c = compare_with_reference(scene);
  EXPECT_LT(c.same_lattice.max_abs, 2e-4);
  EXPECT_LT(c.same_lattice.rmse, 1e-5);
}

}  // namespace
}  // namespace strata
