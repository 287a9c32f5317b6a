// Adaptive sampling on the nested lattice (optics.h, partition/sample_levels.hpp, docs/optics.md):
// off, nothing changes; on, every split of the volume samples the same lattice points with the same
// segments (bricks and devices equal one device, stereo equals mono, skipping is lossless), the GPU
// matches the adaptive CPU reference, and the adaptive lattice buys accuracy per sample. Validation
// runs throughout; a message fails the test.
#include <cstdio>

#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/core/stereo.hpp>
#include <strata/partition/brick_partition.hpp>
#include <strata/partition/sample_levels.hpp>
#include <strata/partition/visibility_order.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::compare;

using AdaptiveSampling = testing::VulkanTest;

bool same_pixels(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b) {
  Image x(int(a.size()), 1), y(int(b.size()), 1);
  x.pixels = a;
  y.pixels = b;
  return bit_identical(x, y);
}

RenderSettings adaptive(RenderSettings settings, int max_level = 3) {
  settings.max_level = max_level;
  return settings;
}

Scene ml_scene(int dims = 48, int size = 64) { return testing::marschner_lobb_scene(dims, size); }

Scene sparse_scene() {
  Scene scene = load_scene_file(std::filesystem::path(STRATA_SOURCE_DIR) / "scenes/sparse.json");
  scene.width = scene.height = 64;
  return scene;
}

// Off: the settings' new fields change nothing, and neither does a level grid set on the caster.
TEST_F(AdaptiveSampling, OffIsUnchanged) {
  for (Scene scene : {ml_scene(), sparse_scene()}) {
    Volume volume = make_volume(scene);
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    RayCaster plain(testing::test_device(), volume, scene.transfer_function);
    Image before = plain.render(rays, scene.width, scene.height, scene.render);
    RayCaster with_grid(testing::test_device(), volume, scene.transfer_function);
    with_grid.set_sample_levels(volume);
    RenderSettings settings = scene.render;
    settings.level_tolerance = 1e-9;
    EXPECT_TRUE(bit_identical(before, with_grid.render(rays, scene.width, scene.height, settings)));
    Image reference_before = render_reference(volume, scene.transfer_function, rays, 24, 24, scene.render);
    EXPECT_TRUE(bit_identical(reference_before, render_reference(volume, scene.transfer_function, rays, 24, 24, settings)));
  }
}

TEST_F(AdaptiveSampling, RefusesWithoutGridAndWithPreintegration) {
  Scene scene = ml_scene(16, 16);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  EXPECT_THROW(caster.render(rays, scene.width, scene.height, adaptive(scene.render)), InputError);
  caster.set_sample_levels(volume);
  RenderSettings settings = adaptive(scene.render);
  settings.preintegration = true;
  try {
    caster.render(rays, scene.width, scene.height, settings);
    FAIL() << "pre-integration with adaptive sampling rendered";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("render.max_level"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("preintegration"), std::string::npos) << e.what();
  }
  settings = adaptive(scene.render, 4);
  EXPECT_THROW(caster.render(rays, scene.width, scene.height, settings), InputError);
}

// The GPU against the adaptive CPU reference on the same nested lattice: the bounds of the fixed
// lattice's same-lattice comparison (test_gpu_vs_reference.cpp). A point the float and double
// positions put in different level cells may be sampled by one and not the other; the bounds hold
// anyway.
TEST_F(AdaptiveSampling, GpuMatchesAdaptiveReference) {
  for (Scene scene : {testing::marschner_lobb_scene(64, 96), sparse_scene()}) {
    Volume volume = make_volume(scene);
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    RayCaster caster(testing::test_device(), volume, scene.transfer_function);
    caster.set_sample_levels(volume);
    RenderSettings settings = adaptive(scene.render);
    FrameTimings fixed_timings, adaptive_timings;
    caster.render(rays, scene.width, scene.height, scene.render, &fixed_timings);
    Image gpu = caster.render(rays, scene.width, scene.height, settings, &adaptive_timings);
    ReferenceStats stats;
    Image reference = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, settings, &stats);
    testing::ImageDifference d = compare(gpu, reference);
    std::printf("adaptive GPU vs reference: max %.3g rmse %.3g; samples GPU %llu reference %llu (fixed %llu)\n",
                d.max_abs, d.rmse, (unsigned long long)adaptive_timings.samples, (unsigned long long)stats.samples,
                (unsigned long long)fixed_timings.samples);
    EXPECT_LT(d.max_abs, 2e-4);
    EXPECT_LT(d.rmse, 1e-5);
    EXPECT_LE(adaptive_timings.samples, fixed_timings.samples);  // both with skipping
  }
}

// Skipping stays lossless with the nested lattice: each brick's image with skipping is the image
// without, bit for bit, and the bricks' sample counts add up to the whole volume's without skipping.
TEST_F(AdaptiveSampling, SkippingIsBitIdentical) {
  for (Scene scene : {sparse_scene(), ml_scene()}) {
    Volume volume = make_volume(scene);
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    Rect all{0, 0, scene.width, scene.height};
    for (int bricks : {1, 3, 5}) {
      RayCaster caster(testing::test_device(), scene.transfer_function);
      caster.set_sample_levels(volume);
      BrickPartition partition = BrickPartition::build(volume, scene.transfer_function, bricks);
      uint64_t samples[2] = {0, 0};
      for (const Brick& brick : partition.bricks()) {
        BrickRegion region = bricks == 1 ? whole_volume_region(volume) : brick_region(volume, brick.lo, brick.hi);
        int handle = caster.add_brick(volume, region);
        PartialImage images[2];
        for (int on = 0; on < 2; ++on) {
          RenderSettings settings = adaptive(scene.render);
          settings.skipping = on == 1;
          FrameTimings timings;
          images[on] = caster.render_partial(handle, rays, scene.width, scene.height, all, settings, &timings);
          samples[on] += timings.samples;
        }
        EXPECT_TRUE(same_pixels(images[0].pixels, images[1].pixels)) << bricks << " bricks, brick " << brick.id;
      }
      std::printf("%d bricks: %llu samples with skipping, %llu without\n", bricks, (unsigned long long)samples[1],
                  (unsigned long long)samples[0]);
      EXPECT_LE(samples[1], samples[0]);
    }
  }
}

// The sort-last split: N devices with several bricks each composite to the one-device image (the
// compositing's own rounding, as test_multi_device.cpp allows), and with termination and skipping off
// every sample is taken by exactly one brick: where no brick is empty (an empty brick is not rendered
// at all) the counts are equal, so the bricks agree on membership.
void expect_devices_equal_one(Scene scene, bool count = true) {
  scene.render.ert_transmittance = 0.0;
  scene.render.skipping = !count;
  scene.render.max_level = 3;
  scene.render.level_tolerance = 1e6;  // loose: every cell as coarse as sigma_max allows, many coarse segments across brick faces
  scene.width = scene.height = 47;
  Volume volume = make_volume(scene);
  SampleLevelGrid grid = sample_level_grid(volume, scene.transfer_function);
  RayCaster single(testing::test_device(), volume, scene.transfer_function);
  single.set_sample_levels(grid);
  Camera oblique = scene.camera, inside = scene.camera, ortho = scene.camera;
  inside.eye = {0.31, -0.22, 0.13};
  inside.target = {0.9, 1.0, 0.2};
  inside.fov_y_deg = 100.0;
  ortho.projection = Projection::orthographic;
  ortho.eye = {3.0, -2.0, 2.5};
  ortho.target = glm::dvec3(0.0);
  ortho.ortho_height = 3.0;
  for (int devices : {2, 3, 4}) {
    MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {devices, 2, {}});
    renderer.set_sample_levels(grid);
    for (const Camera& camera : {oblique, inside, ortho}) {
      scene.camera = camera;
      CameraRays rays = camera_rays(camera, scene.width, scene.height);
      FrameTimings timings;
      Image one = single.render(rays, scene.width, scene.height, scene.render, &timings);
      MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
      std::vector<const PartialImage*> ordered;
      for (int brick : visibility_order(renderer.partition(), volume, camera))
        ordered.push_back(&frame.partials[std::size_t(brick)]);
      Image many = composite_front_to_back(ordered, scene.width, scene.height);
      EXPECT_LE(compare(many, one).max_abs, 1e-5) << devices << " devices, eye " << camera.eye.x;
      if (count && renderer.empty_bricks() == 0)
        EXPECT_EQ(frame.samples, timings.samples) << devices << " devices, eye " << camera.eye.x;
    }
  }
}

TEST_F(AdaptiveSampling, DevicesEqualOneDeviceOnMarschnerLobb) { expect_devices_equal_one(ml_scene(40, 47)); }

TEST_F(AdaptiveSampling, DevicesEqualOneDeviceOnASparseScene) {
  Scene scene = ml_scene(40, 47);
  scene.volume.generator = Generator::sphere;
  scene.volume.radius = 0.45;
  scene.volume.value_inside = 0.9;
  scene.volume.value_outside = 0.1;
  expect_devices_equal_one(scene, false);  // with skipping
}

// Both eyes in one dispatch per brick equal each eye alone, bit for bit, brick by brick.
TEST_F(AdaptiveSampling, StereoBricksEqualMono) {
  Scene scene = ml_scene();
  Volume volume = make_volume(scene);
  StereoSettings stereo;
  stereo.mode = StereoMode::side_by_side;
  StereoPair pair = stereo_pair(scene.camera, scene.width, scene.height, stereo);
  CameraRays eyes[] = {pair.left, pair.right};
  Rect all{0, 0, scene.width, scene.height};
  Rect both[] = {all, all};
  RayCaster caster(testing::test_device(), scene.transfer_function);
  caster.set_sample_levels(volume);
  BrickPartition partition = BrickPartition::build(volume, scene.transfer_function, 4);
  for (const Brick& brick : partition.bricks()) {
    int handle = caster.add_brick(volume, brick_region(volume, brick.lo, brick.hi));
    std::vector<PartialImage> pair_images =
        caster.render_partials(handle, eyes, scene.width, scene.height, both, adaptive(scene.render));
    for (int e = 0; e < 2; ++e) {
      PartialImage mono = caster.render_partial(handle, eyes[e], scene.width, scene.height, all, adaptive(scene.render));
      EXPECT_TRUE(same_pixels(pair_images[std::size_t(e)].pixels, mono.pixels)) << "brick " << brick.id << ", eye " << e;
    }
  }
}

// What adaptive sampling is for: a volume with smooth (here constant) regions of sigma > 0 and
// detail elsewhere, a ball of fog with a hard rim. The nested lattice takes fewer samples than the
// fixed lattice of its base step at the same error against the converged reference, and it is
// clearly closer to that reference than a fixed lattice taking about as many samples as it does. (On
// Marschner-Lobb, detail everywhere, it gains little: see docs/optics.md.)
TEST_F(AdaptiveSampling, FewerSamplesAtNearlyTheSameError) {
  Scene scene = testing::constant_box_scene({0.9, 0.8, 0.3}, 1.0, 160);
  scene.volume.generator = Generator::sphere;
  scene.volume.value_inside = 0.8;
  scene.volume.value_outside = 0.0;
  scene.volume.radius = 0.8;
  scene.volume.type = VoxelType::float32;
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.2, 0.3, 0.9), 0.0}, {1.0, glm::dvec3(0.9, 0.8, 0.3), 4.0}});
  scene.camera.eye = {2.2, -2.9, 1.4};
  scene.width = scene.height = 64;
  scene.render.step = 0.5 * scene.spacing.x;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  caster.set_sample_levels(volume);
  {
    SampleLevelGrid grid = sample_level_grid(volume, scene.transfer_function);
    int count[4] = {};
    for (int z = 0; z < grid.cells.z; ++z)
      for (int y = 0; y < grid.cells.y; ++y)
        for (int x = 0; x < grid.cells.x; ++x) ++count[sample_level(grid, {x, y, z}, adaptive(scene.render), volume.spacing)];
    std::printf("cells per level: %d %d %d %d\n", count[0], count[1], count[2], count[3]);
  }
  Image truth = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                 converged_settings(volume, scene.render));
  FrameTimings fixed_t, adaptive_t, coarse_t;
  double fixed = compare(caster.render(rays, scene.width, scene.height, scene.render, &fixed_t), truth).rmse;
  double adapted = compare(caster.render(rays, scene.width, scene.height, adaptive(scene.render), &adaptive_t), truth).rmse;
  RenderSettings coarse = scene.render;
  coarse.step *= double(fixed_t.samples) / double(adaptive_t.samples);  // about as many samples as adaptive
  double same_count = compare(caster.render(rays, scene.width, scene.height, coarse, &coarse_t), truth).rmse;
  std::printf("fixed: %llu samples rmse %.3g; adaptive: %llu samples rmse %.3g; fixed at step %.4g: %llu samples rmse %.3g\n",
              (unsigned long long)fixed_t.samples, fixed, (unsigned long long)adaptive_t.samples, adapted, coarse.step,
              (unsigned long long)coarse_t.samples, same_count);
  // Measured (lavapipe): fixed 388379 samples, RMSE 8.75e-5; adaptive 302263, 8.75e-5; fixed with
  // 322123 samples 1.39e-4.
  EXPECT_LT(double(adaptive_t.samples), 0.85 * double(fixed_t.samples));
  EXPECT_LT(adapted, 1.05 * fixed + 1e-6);
  EXPECT_LT(adapted, 0.8 * same_count);
}

}  // namespace
}  // namespace strata
