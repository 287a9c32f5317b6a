// The optical model's numerics on the GPU, in every pipeline that accumulates a ray: the colour of thin
// fog over 1e5 samples, saturation at any sigma a float holds, and the largest colours a scene may give.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/core/image_difference.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/core/stereo.hpp>
#include "test_scenes.hpp"
#include <strata/partition/visibility_order.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using OpticsGpu = testing::VulkanTest;

const glm::dvec3 kFogColour(0.7, 0.3, 1.0);

// A 2-unit box of thin fog seen head on, sampled 1e5 times along every ray: sigma d = 1e-7 a sample.
Scene thin_fog_scene() {
  Scene scene = testing::constant_box_scene(kFogColour, 5e-3, 8);
  scene.camera.eye = {0.0, -4.0, 0.0};
  scene.camera.up = {0.0, 0.0, 1.0};
  scene.camera.fov_y_deg = 12.0;
  scene.width = scene.height = 8;
  scene.render.step = 2e-5;
  return scene;
}

// The worst relative error of colour / alpha against `colour`, over the pixels that see the fog.
double worst_colour_error(const Image& image, glm::dvec3 colour) {
  double worst = 0.0;
  int seen = 0;
  for (const glm::vec4& p : image.pixels) {
    if (!std::isfinite(p.r) || !std::isfinite(p.g) || !std::isfinite(p.b) || !std::isfinite(p.a))
      return std::numeric_limits<double>::quiet_NaN();
    if (p.a <= 0.0f) continue;
    ++seen;
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(p[c]) / double(p.a) / colour[c] - 1.0));
  }
  return seen > int(image.pixels.size()) / 2 ? worst : std::numeric_limits<double>::quiet_NaN();
}

// Regression: thin fog's alpha was exact to the last bit, but its colour came out up to 1e-3 relative
// low or high (0.69933 of alpha where the transfer function says 0.7): the radiance was a plain float
// sum. Now every pipeline keeps the colour of a homogeneous medium to 1e-6 over 1e5 samples.
TEST_F(OpticsGpu, ThinFogColourIsAsExactAsItsAlphaInEveryPipeline) {
  Scene scene = thin_fog_scene();
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  auto render = [&](RenderSettings settings) { return caster.render(rays, scene.width, scene.height, settings); };

  Image point = render(scene.render);
  const int x = scene.width / 2, y = scene.height / 2;
  Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
  const double sigma = double(float(5e-3));  // what the GPU's table holds
  const double expected_alpha =
      -std::expm1(-sigma * testing::chord_length(ray.origin, ray.direction, volume.box_lo(), volume.box_hi()));
  EXPECT_NEAR(point.at(x, y).a / expected_alpha, 1.0, 1e-6) << "alpha, the closed form";
  EXPECT_LT(worst_colour_error(point, kFogColour), 1e-6) << "point sampling";

  RenderSettings shaded = scene.render;
  shaded.shading = true;  // the field is constant: the head-on colour c (ambient + diffuse)
  EXPECT_LT(worst_colour_error(render(shaded), kFogColour * (shaded.lighting.ambient + shaded.lighting.diffuse)), 1e-6)
      << "shading";
  RenderSettings preintegrated = scene.render;
  preintegrated.preintegration = true;
  EXPECT_LT(worst_colour_error(render(preintegrated), kFogColour), 1e-6) << "pre-integration";
  RenderSettings cubic = scene.render;
  cubic.filter = Filter::cubic;
  EXPECT_LT(worst_colour_error(render(cubic), kFogColour), 1e-6) << "cubic filter";

  // Four bricks, each a thin partial, blended with "over": the colour survives the compositing too.
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {4, 1, {}});
  EXPECT_LT(worst_colour_error(testing::composited(renderer, scene, volume), kFogColour), 1e-6) << "4 bricks";
  // Both eyes of a stereo pair, which share the dispatch.
  StereoPair pair = stereo_pair(scene.camera, scene.width, scene.height, {});
  CameraRays eyes[] = {pair.left, pair.right};
  MultiDeviceRenderer one(testing::test_instance(), volume, scene.transfer_function, {1, 1, {}});
  MultiDeviceFrame frame = one.render(eyes, scene.width, scene.height, scene.render);
  for (const auto* partials : {&frame.partials, &frame.second_eye_partials}) {
    std::vector<const PartialImage*> only{&partials->front()};
    EXPECT_LT(worst_colour_error(composite_front_to_back(only, scene.width, scene.height), kFogColour), 1e-6)
        << "stereo eye";
  }
}

// The scene: a 16^3 sphere, sigma rising from 0 to `sigma` over [0, 1], seen from far away.
Scene dense_sphere_scene(double sigma) {
  Scene scene;
  scene.volume.generator = Generator::sphere;
  scene.volume.dims = glm::ivec3(16);
  scene.volume.radius = 6.0;
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.0), 0.0}, {1.0, glm::dvec3(1.0), sigma}});
  scene.camera.eye = {0.0, -40.0, 10.0};
  scene.width = scene.height = 32;
  return scene;
}

// Sigma 1e100 (a finite double) became +inf in the float table and gave NaN pixels; such values are now
// refused (test_transfer_function.cpp, numerics_tests.sh). Every sigma a float holds must saturate:
// the image is finite, opaque where the sphere is hit, and the GPU matches the reference, also where
// sigma times a segment overflows float (the compensated depth sum would make (inf - x) - inf = NaN
// of it) and across bricks.
TEST_F(OpticsGpu, AnySigmaAFloatHoldsSaturatesAsInTheReference) {
  for (double sigma : {1e10, 1e30, 1e38, kMaxSigma}) {
    Scene scene = dense_sphere_scene(sigma);
    Volume volume = make_volume(scene);
    RayCaster caster(testing::test_device(), volume, scene.transfer_function);
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    for (bool preintegration : {false, true})
      for (bool shading : {false, true}) {
        RenderSettings settings = scene.render;
        settings.preintegration = preintegration;
        settings.shading = shading;
        settings.step = shading ? 0.5 : 4.0;  // 4: sigma times a segment overflows float
        settings.ert_transmittance = 0.0;  // no early exit: every later sample meets the saturated depth
        Image gpu = caster.render(rays, scene.width, scene.height, settings);
        Image reference = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, settings);
        ASSERT_EQ(non_finite_pixels(gpu).count, 0u) << sigma << " " << preintegration << shading;
        ASSERT_EQ(non_finite_pixels(reference).count, 0u) << sigma << " " << preintegration << shading;
        int opaque = 0;
        for (std::size_t i = 0; i < gpu.pixels.size(); ++i) {
          opaque += reference.pixels[i].a == 1.0f;
          if (reference.pixels[i].a == 1.0f) {
            EXPECT_EQ(gpu.pixels[i].a, 1.0f) << i;
          }
        }
        EXPECT_GT(opaque, 50) << "the sphere should be hit";
        // Where a ray saturates at its first sample of v > 0, the colour is that small v: the float
        // trilinear value against the double one.
        EXPECT_LT(testing::compare(gpu, reference).max_abs, 2e-3) << sigma << " " << preintegration << shading;
      }
    // Three bricks: rays start again in each, and another brick's samples have length 0.
    scene.render.step = 4.0;
    MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {3, 1, {}});
    Image bricks = testing::composited(renderer, scene, volume);
    EXPECT_EQ(non_finite_pixels(bricks).count, 0u) << sigma;
    EXPECT_LT(testing::compare(bricks, caster.render(rays, scene.width, scene.height, scene.render)).max_abs, 1e-5);
  }
}

// The largest colour a scene may give (kMaxColor), lit with the strongest lighting it may give: every
// emission and radiance stays finite in float.
TEST_F(OpticsGpu, TheLargestColoursUnderTheStrongestLightingStayFinite) {
  Scene scene = dense_sphere_scene(0.5);
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(kMaxColor), 0.0}, {1.0, glm::dvec3(kMaxColor), 2.0}});
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RenderSettings settings = scene.render;
  settings.shading = true;
  settings.lighting = {1e3, 1e3, 1e3, 1e4};
  for (bool preintegration : {false, true}) {
    settings.preintegration = preintegration;
    Image gpu = caster.render(rays, scene.width, scene.height, settings);
    Image reference = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, settings);
    EXPECT_EQ(non_finite_pixels(gpu).count, 0u);
    EXPECT_EQ(non_finite_pixels(reference).count, 0u);
    float brightest = 0.0f;
    for (const glm::vec4& p : gpu.pixels) brightest = std::max(brightest, p.r);
    EXPECT_GT(brightest, 1e32f) << "the colour reached the image";
    EXPECT_LE(brightest, 2.1e33f) << "at most colour (ambient + diffuse) + specular";
  }
}

// Regression: with lighting, a spacing of 1e-30 or 1e30 gave NaN pixels: the gradient's square and
// epsilon^2 overflowed (or underflowed to 0 / 0) in float, and in double at 1e-300. The gradient is now
// in units of epsilon, so shading does not depend on the scale of the scene at all: the same scene
// scaled by s (spacing, camera, step, 1 / sigma) renders the same image.
TEST_F(OpticsGpu, ShadingDoesNotDependOnTheSceneScale) {
  auto scaled = [](double s) {
    Scene scene = testing::marschner_lobb_scene(16, 24);
    scene.spacing *= s;
    scene.camera.eye *= s;
    scene.render.step *= s;
    scene.render.shading = true;
    std::vector<ControlPoint> points = scene.transfer_function.points();
    for (ControlPoint& p : points) p.sigma /= s;
    scene.transfer_function = TransferFunction(points);
    return scene;
  };
  Scene unit = scaled(1.0);
  Volume unit_volume = make_volume(unit);
  RayCaster unit_caster(testing::test_device(), unit_volume, unit.transfer_function);
  Image expected = unit_caster.render(camera_rays(unit.camera, unit.width, unit.height), unit.width, unit.height,
                                      unit.render);
  for (double s : {1e-30, 1e-12, 1e12, 1e30}) {
    Scene scene = scaled(s);
    Volume volume = make_volume(scene);
    RayCaster caster(testing::test_device(), volume, scene.transfer_function);
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    Image gpu = caster.render(rays, scene.width, scene.height, scene.render);
    Image reference = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
    EXPECT_LT(testing::compare(gpu, expected).max_abs, 1e-4) << "scale " << s;
    EXPECT_LT(testing::compare(gpu, reference).max_abs, 2e-4) << "scale " << s;
  }
}

// A float volume whose values lie far outside its range (here 0..63 against [0, 1e-30]) has gradients
// beyond what float can square: with lighting they made NaN pixels. They shade as the reference does.
TEST_F(OpticsGpu, HugeGradientsOfAFloatVolumeShadeFinitely) {
  Volume volume;
  volume.dims = glm::ivec3(8);
  volume.spacing = glm::dvec3(0.25);
  volume.type = VoxelType::float32;
  volume.value_range = {0.0, 1e-30};
  volume.data.resize(volume.voxel_count() * sizeof(float));
  auto* voxels = reinterpret_cast<float*>(volume.data.data());
  for (std::size_t i = 0; i < volume.voxel_count(); ++i) voxels[i] = float(i % 64) * float(i % 3 == 0);
  TransferFunction tf({{0.0, glm::dvec3(0.2, 0.4, 0.9), 0.0}, {1.0, glm::dvec3(0.2, 0.4, 0.9), 3.0}});
  Camera camera;
  camera.eye = {2.1, -2.9, 1.7};
  CameraRays rays = camera_rays(camera, 24, 24);
  RenderSettings settings;
  settings.step = 0.1;
  settings.shading = true;
  RayCaster caster(testing::test_device(), volume, tf);
  Image gpu = caster.render(rays, 24, 24, settings);
  Image reference = render_reference(volume, tf, rays, 24, 24, settings);
  ASSERT_EQ(non_finite_pixels(gpu).count, 0u);
  ASSERT_EQ(non_finite_pixels(reference).count, 0u);
  EXPECT_LT(testing::compare(gpu, reference).max_abs, 1e-3);
}

}  // namespace
}  // namespace strata
