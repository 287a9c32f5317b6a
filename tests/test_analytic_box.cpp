// The GPU ray caster on a constant-density box against the closed form c (1 - exp(-sigma L)), L the
// exact chord: the lattice clips segments to the box, so this holds for any step.
#include <gtest/gtest.h>

#include "test_scenes.hpp"
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::chord_length;

class AnalyticBox : public testing::VulkanTest {
 protected:
  // Max abs error over every pixel and channel against the closed form.
  double worst_error(RayCaster& caster, const Scene& scene, const Volume& volume) {
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    Image image = caster.render(rays, scene.width, scene.height, scene.render);
    glm::dvec4 tf = scene.transfer_function.evaluate(0.5);
    DifferenceSum worst;
    int covered = 0;
    for (int y = 0; y < scene.height; ++y)
      for (int x = 0; x < scene.width; ++x) {
        Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
        double length = chord_length(ray.origin, ray.direction, volume.box_lo(), volume.box_hi());
        covered += length > 0.0;
        double alpha = -std::expm1(-tf.w * length);
        glm::dvec4 expected(glm::dvec3(tf) * alpha, alpha);
        for (int c = 0; c < 4; ++c) worst.add(double(image.at(x, y)[c]), expected[c]);
      }
    EXPECT_GT(covered, scene.width * scene.height / 10) << "the view should see the box";
    return worst.max_abs();
  }
};

TEST_F(AnalyticBox, ObliquePerspectiveForStepsFromHundredthToFive) {
  Scene scene = testing::constant_box_scene({0.9, 0.6, 0.3}, 1.3);
  scene.camera.eye = {2.7, -3.1, 1.9};
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  for (double step : {0.01, 0.03, 0.1, 0.37, 1.0, 2.5, 5.0}) {
    scene.render.step = step;
    EXPECT_LE(worst_error(caster, scene, volume), 1e-4) << "step " << step;
  }
}

TEST_F(AnalyticBox, EyeInsideTheBox) {
  Scene scene = testing::constant_box_scene({0.2, 0.8, 0.5}, 2.0);
  scene.camera.eye = {0.3, -0.4, 0.2};
  scene.camera.target = {0.3, 1.0, 0.0};
  scene.camera.fov_y_deg = 110.0;
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  for (double step : {0.01, 0.2, 5.0}) {
    scene.render.step = step;
    EXPECT_LE(worst_error(caster, scene, volume), 1e-4) << "step " << step;
  }
}

TEST_F(AnalyticBox, OrthographicAlongAnAxis) {
  Scene scene = testing::constant_box_scene({1.0, 1.0, 1.0}, 0.7);
  scene.camera.projection = Projection::orthographic;
  scene.camera.eye = {0.0, -4.0, 0.0};
  scene.camera.up = {0, 0, 1};
  scene.camera.ortho_height = 2.6;  // the box's faces fall inside the image: edge pixels miss
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  for (double step : {0.01, 0.3, 5.0}) {
    scene.render.step = step;
    EXPECT_LE(worst_error(caster, scene, volume), 1e-4) << "step " << step;
  }
}

TEST_F(AnalyticBox, HighExtinctionSaturatesWithoutNaN) {
  Scene scene = testing::constant_box_scene({0.4, 0.5, 0.6}, 1e4);
  scene.camera.eye = {2.7, -3.1, 1.9};
  scene.render.step = 0.1;  // sigma d = 1e3
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  EXPECT_LE(worst_error(caster, scene, volume), 1e-4);
}

TEST_F(AnalyticBox, ThinFogOverAHundredThousandStepsOnTheGpu) {
  // sigma d = 1e-7 over 1e5 steps: the opacity must match the closed form to 1e-5 relative, which
  // takes the compensated depth sum of optics.h (a plain float sum is off by 5e-4 here).
  Scene scene = testing::constant_box_scene({1.0, 1.0, 1.0}, 5e-3);
  scene.camera.projection = Projection::orthographic;
  scene.camera.eye = {0.0, -4.0, 0.0};
  scene.camera.ortho_height = 1.0;
  scene.width = scene.height = 4;
  scene.render.step = 2e-5;
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  FrameTimings timings;
  Image image = caster.render(camera_rays(scene.camera, 4, 4), 4, 4, scene.render, &timings);
  EXPECT_GE(timings.samples, 16u * 100000u);
  double exact = -std::expm1(-5e-3 * 2.0);
  for (const glm::vec4& pixel : image.pixels) EXPECT_NEAR(pixel.a / exact, 1.0, 1e-5);
}

TEST_F(AnalyticBox, RaysOfNearlyTheLoopLimitMarchToTheEnd) {
  // llvmpipe ends a shader's loops after 65535 trips in all, and counts the trips of a loop nested
  // in the march that its compiler does not unroll (a trial with the ray set-up inside the march
  // loop was cut at a third of the limit by the box test's loop). 150,000 samples a ray with
  // skipping on is 37,500 trips of four: a second counted trip per trip would cut it.
  Scene scene = testing::constant_box_scene({1.0, 1.0, 1.0}, 0.5);
  scene.camera.projection = Projection::orthographic;
  scene.camera.eye = {0.0, -4.0, 0.0};
  scene.camera.ortho_height = 1.0;
  scene.width = scene.height = 4;
  scene.render.step = 2.0 / 150000.0;
  scene.render.ert_transmittance = 0.0;
  scene.render.skipping = true;
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  FrameTimings timings;
  Image image = caster.render(camera_rays(scene.camera, 4, 4), 4, 4, scene.render, &timings);
  EXPECT_GE(timings.samples, 16u * 150000u);
  double exact = -std::expm1(-0.5 * 2.0);
  for (const glm::vec4& pixel : image.pixels) EXPECT_NEAR(pixel.a / exact, 1.0, 1e-4);
}

}  // namespace
}  // namespace strata
