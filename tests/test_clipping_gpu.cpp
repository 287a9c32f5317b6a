// Clipping on the GPU (docs/optics.md, "Clipping"): a homogeneous box cut by a plane and a crop box
// against the closed form at any step, planes through the eye and along the rays, crops of nothing
// and of everything, and the promises with clipping on: N devices equal one, skipping is lossless,
// stereo and the time partition work, the GPU agrees with the reference, and bricks the clipping
// removes are never uploaded.
#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/core/stereo.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/partition/visibility_order.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/partition/sample_levels.hpp>
#include <strata/render/ray_caster.hpp>

#include "clipped_chord.hpp"
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::clipped_chord;
using testing::compare;
using testing::composited;

using ClippingGpu = testing::VulkanTest;

Image single_device(const Scene& scene, const Volume& volume) {
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  return caster.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render);
}

double closed_form_error(const Scene& scene, const Volume& volume, const Image& image, int* covered = nullptr) {
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  glm::dvec4 tf = scene.transfer_function.evaluate(0.5);
  int seen = 0;
  double worst = testing::max_abs_error(image, [&](int x, int y) {
    Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
    double length = clipped_chord(ray.origin, ray.direction, volume.box_lo(), volume.box_hi(), scene.render.clip);
    seen += length > 0.0;
    double alpha = -std::expm1(-tf.w * length);
    return glm::dvec4(glm::dvec3(tf) * alpha, alpha);
  });
  if (covered != nullptr) *covered = seen;
  return worst;
}

Scene cut_box_scene() {
  Scene scene = testing::constant_box_scene({0.9, 0.6, 0.3}, 1.3);
  scene.camera.eye = {2.7, -3.1, 1.9};
  scene.render.clip = testing::oblique_cut();
  return scene;
}

// A sparse scene (a ball in empty space, so skipping skips) cut by two planes and a crop box.
Scene cut_sparse_scene() {
  Scene scene = testing::marschner_lobb_scene(40, 47);
  scene.volume.generator = Generator::sphere;
  scene.volume.radius = 0.6;
  scene.volume.value_inside = 0.9;
  scene.volume.value_outside = 0.1;
  scene.render.ert_transmittance = 0.0;
  scene.render.clip.planes = {{{0.4, -0.7, 0.3}, -0.1}, {{-0.2, 0.1, -1.0}, -0.35}};
  scene.render.clip.crop = CropBox{{-0.8, -0.9, -1.0}, {0.55, 1.0, 0.7}};
  return scene;
}

TEST_F(ClippingGpu, ObliquePlaneAndCropMatchTheClosedFormAtEveryStep) {
  Scene scene = cut_box_scene();
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  for (double step : {0.01, 0.03, 0.1, 0.37, 1.0, 2.5, 5.0}) {
    scene.render.step = step;
    int covered = 0;
    double error = closed_form_error(scene, volume, caster.render(rays, scene.width, scene.height, scene.render),
                                     &covered);
    RenderSettings unclipped = scene.render;
    unclipped.clip = {};
    Scene whole = scene;
    whole.render = unclipped;
    double box_error = closed_form_error(whole, volume, caster.render(rays, scene.width, scene.height, unclipped));
    std::printf("step %g: max abs error %.3g against the closed form (the unclipped box: %.3g)\n", step, error,
                box_error);
    // 1e-6 of the issue is below what float ray set-up gives the unclipped box here (1.34e-6 measured, the clipped box 1.33e-6):
    // clipping must add no more than that rounding again.
    EXPECT_LE(error, 2e-6) << "step " << step;
    EXPECT_GT(covered, 300);
  }
}

TEST_F(ClippingGpu, APlaneThroughTheEyeAndAPlaneAlongTheRays) {
  Scene scene = testing::constant_box_scene({0.2, 0.8, 0.5}, 2.0);
  scene.camera.eye = {2.7, -3.1, 1.9};
  glm::dvec3 normal = glm::normalize(glm::cross(scene.camera.target - scene.camera.eye, glm::dvec3(0.2, 0.3, 1.0)));
  scene.render.clip.planes = {{normal, glm::dot(normal, scene.camera.eye)}};
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  int covered = 0;
  for (double step : {0.05, 0.7}) {
    scene.render.step = step;
    EXPECT_LE(closed_form_error(scene, volume, caster.render(rays, scene.width, scene.height, scene.render), &covered),
              2e-6) << "through the eye, step " << step;
    EXPECT_GT(covered, 200);
  }
  scene.camera.projection = Projection::orthographic;
  scene.camera.eye = {0.0, -4.0, 0.0};
  scene.camera.up = {0, 0, 1};
  scene.camera.ortho_height = 2.6;
  scene.render.clip.planes = {{{1.0, 0.0, 0.0}, 0.3}};
  rays = camera_rays(scene.camera, scene.width, scene.height);
  EXPECT_LE(closed_form_error(scene, volume, caster.render(rays, scene.width, scene.height, scene.render), &covered),
            2e-6) << "along the rays";
  EXPECT_GT(covered, 200);
}

TEST_F(ClippingGpu, ACropOfTheWholeVolumeEqualsNoCropBitForBit) {
  Scene scene = testing::marschner_lobb_scene(32, 40);
  Volume volume = make_volume(scene);
  Image plain = single_device(scene, volume);
  scene.render.clip.crop = CropBox{volume.box_lo(), volume.box_hi()};
  EXPECT_EQ(single_device(scene, volume).pixels, plain.pixels);
  scene.render.shading = true;
  scene.render.clip.crop.reset();
  Image shaded = single_device(scene, volume);
  scene.render.clip.crop = CropBox{volume.box_lo() - 1.0, volume.box_hi() + 1.0};
  EXPECT_EQ(single_device(scene, volume).pixels, shaded.pixels) << "a crop around the whole volume";
}

TEST_F(ClippingGpu, ACropThatRemovesEverythingIsTransparentAndUploadsNothing) {
  Scene scene = testing::marschner_lobb_scene(32, 40);
  scene.render.clip.crop = CropBox{glm::dvec3(3.0), glm::dvec3(4.0)};
  Volume volume = make_volume(scene);
  for (const glm::vec4& p : single_device(scene, volume).pixels) EXPECT_EQ(p, glm::vec4(0.0f));
  MultiDeviceOptions options{2, 4, {}};
  options.clip = scene.render.clip;
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  EXPECT_EQ(renderer.uploads(), 0);
  Image image = composited(renderer, scene, volume);
  EXPECT_EQ(renderer.dispatches(), 0);
  for (const glm::vec4& p : image.pixels) EXPECT_EQ(p, glm::vec4(0.0f));
}

TEST_F(ClippingGpu, BricksTheClippingRemovesAreNeitherUploadedNorDispatched) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  scene.render.ert_transmittance = 0.0;
  scene.render.clip.planes = {{{1.0, 0.2, 0.1}, 0.35}};
  Volume volume = make_volume(scene);
  MultiDeviceOptions options{2, 8, {}};
  options.clip = scene.render.clip;
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  int clipped = 0;
  for (int id = 0; id < 16; ++id) clipped += renderer.brick_clipped(id);
  ASSERT_GE(clipped, 4) << "the plane should cut away a good part of the bricks";
  ASSERT_LT(clipped, 16);
  EXPECT_EQ(renderer.uploads(), 16 - clipped);
  Image image = composited(renderer, scene, volume);
  EXPECT_EQ(renderer.dispatches(), 16 - clipped);
  EXPECT_LE(compare(image, single_device(scene, volume)).max_abs, 1e-5);
  RenderSettings other = scene.render;
  other.clip.planes[0].offset = 0.0;
  EXPECT_THROW(renderer.render(camera_rays(scene.camera, 48, 48), 48, 48, other), std::invalid_argument)
      << "the renderer does not hold the bricks another clipping needs";
}

TEST_F(ClippingGpu, BricksEqualOneDeviceWithClipping) {
  Scene scene = cut_sparse_scene();
  Volume volume = make_volume(scene);
  std::vector<glm::dvec3> eyes = {{0.1, -3.5, 0.4}, {0.21, -0.13, 0.17}};
  for (glm::dvec3 eye : eyes) {
    scene.camera.eye = eye;
    const bool inside = eye == eyes[1];
    scene.camera.target = inside ? glm::dvec3(0.9, 1.0, 0.2) : glm::dvec3(0.0);
    scene.camera.fov_y_deg = inside ? 100.0 : 35.0;
    Image one = single_device(scene, volume);
    Image same_bricks;
    for (auto [devices, bricks] : {std::pair{1, 8}, std::pair{2, 4}, std::pair{8, 1}, std::pair{3, 1}}) {
      MultiDeviceOptions options{devices, bricks, {}};
      options.clip = scene.render.clip;
      MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
      Image image = composited(renderer, scene, volume);
      EXPECT_LE(compare(image, one).max_abs, 1e-5) << devices << " x " << bricks << ", eye " << eye.x;
      if (devices * bricks != 8) continue;
      if (same_bricks.pixels.empty()) same_bricks = image;
      else EXPECT_EQ(image.pixels, same_bricks.pixels) << "the same 8 bricks on " << devices << " devices";
    }
  }
}

TEST_F(ClippingGpu, SkippingStaysBitIdenticalWithClipping) {
  Scene scene = cut_sparse_scene();
  scene.volume.radius = 0.35;  // more empty space inside the clipped region
  Volume volume = make_volume(scene);
  for (bool preintegration : {false, true}) {
    for (int max_level : {0, 2}) {
      if (preintegration && max_level > 0) continue;
      scene.render.preintegration = preintegration;
      scene.render.max_level = max_level;
      RayCaster caster(testing::test_device(), volume, scene.transfer_function);
      if (max_level > 0) caster.set_sample_levels(volume);
      CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
      scene.render.skipping = false;
      FrameTimings all;
      Image off = caster.render(rays, scene.width, scene.height, scene.render, &all);
      scene.render.skipping = true;
      FrameTimings timings;
      Image on = caster.render(rays, scene.width, scene.height, scene.render, &timings);
      EXPECT_EQ(on.pixels, off.pixels) << "preintegration " << preintegration << ", max_level " << max_level;
      std::printf("preintegration %d, max_level %d: %llu samples with skipping, %llu without\n", int(preintegration),
                  max_level, (unsigned long long)timings.samples, (unsigned long long)all.samples);
      EXPECT_LT(double(timings.samples), 0.8 * double(all.samples)) << "skipping should skip";
      if (preintegration) continue;  // the bricks' case once per lattice
      MultiDeviceOptions options{3, 2, {}};
      options.clip = scene.render.clip;
      options.reach = sample_reach(scene.render, volume.spacing);
      MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
      if (max_level > 0) renderer.set_sample_levels(sample_level_grid(volume, scene.transfer_function));
      Image bricks_on = composited(renderer, scene, volume);
      scene.render.skipping = false;
      EXPECT_EQ(composited(renderer, scene, volume).pixels, bricks_on.pixels) << "on 3 devices";
    }
  }
}

TEST_F(ClippingGpu, StereoEyesEqualTheirMonoRendersWithClipping) {
  Scene scene = cut_sparse_scene();
  Volume volume = make_volume(scene);
  MultiDeviceOptions options{2, 2, {}};
  options.clip = scene.render.clip;
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  StereoSettings stereo;
  stereo.mode = StereoMode::side_by_side;
  stereo.eye_separation = 0.3;
  StereoPair pair = stereo_pair(scene.camera, scene.width, scene.height, stereo);
  std::vector<CameraRays> eyes = {pair.left, pair.right};
  MultiDeviceFrame both = renderer.render(eyes, scene.width, scene.height, scene.render);
  MultiDeviceFrame left = renderer.render(pair.left, scene.width, scene.height, scene.render);
  MultiDeviceFrame right = renderer.render(pair.right, scene.width, scene.height, scene.render);
  ASSERT_EQ(both.partials.size(), left.partials.size());
  for (std::size_t i = 0; i < both.partials.size(); ++i) {
    EXPECT_EQ(both.partials[i].pixels, left.partials[i].pixels) << "left eye, brick " << i;
    EXPECT_EQ(both.second_eye_partials[i].pixels, right.partials[i].pixels) << "right eye, brick " << i;
  }
  RayCaster single(testing::test_device(), volume, scene.transfer_function);
  Image mono_left = single.render(pair.left, scene.width, scene.height, scene.render);
  double ink = 0.0;
  for (const glm::vec4& p : mono_left.pixels) ink += p.a;
  EXPECT_GT(ink, 10.0) << "the clipped ball should show";
  Camera left_camera = scene.camera;
  left_camera.eye = pair.left_eye;
  std::vector<const PartialImage*> ordered;
  for (int brick : visibility_order(renderer.partition(), volume, left_camera))
    ordered.push_back(&both.partials[std::size_t(brick)]);
  EXPECT_LE(compare(composite_front_to_back(ordered, scene.width, scene.height), mono_left).max_abs, 1e-5);
}

TEST_F(ClippingGpu, TheTimePartitionEqualsOneDeviceWithClipping) {
  Scene scene = cut_sparse_scene();
  Volume volume = make_volume(scene);
  MultiDeviceOptions options{2, 1, {}};
  options.partition = Partition::time;
  options.clip = scene.render.clip;
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  MultiDeviceFrame frame =
      renderer.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render);
  const PartialImage* whole = &frame.partials.at(0);
  Image image = composite_front_to_back(std::span(&whole, 1), scene.width, scene.height);
  EXPECT_EQ(image.pixels, single_device(scene, volume).pixels);
}

TEST_F(ClippingGpu, GpuMatchesTheReferenceOnTheSameLatticeWithClipping) {
  Scene scene = testing::marschner_lobb_scene(64, 96);
  scene.render.clip.planes = {{{0.4, -0.7, 0.3}, -0.1}};
  scene.render.clip.crop = CropBox{{-0.8, -0.9, -1.0}, {0.55, 1.0, 0.7}};
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  Image gpu = single_device(scene, volume);
  Image same = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
  testing::ImageDifference d = compare(gpu, same);
  std::printf("same lattice with clipping: max %.3g rmse %.3g\n", d.max_abs, d.rmse);
  EXPECT_LT(d.max_abs, 2e-4);  // GpuVsReference.MarschnerLobb's bounds, unclipped
  EXPECT_LT(d.rmse, 1e-5);
}

}  // namespace
}  // namespace strata
