// Empty-space skipping is lossless: every image with skipping is bit-identical (as float pixels) to
// the image without, and skipping really skips (fewer samples taken). Validation (synchronization
// included) runs throughout; a message fails the test.
#include <cstring>

#include <gtest/gtest.h>

#include <strata/partition/brick_partition.hpp>
#include <strata/core/stereo.hpp>
#include "test_scenes.hpp"
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using Skipping = testing::VulkanTest;

// Bit for bit and finite (image_difference.hpp): two NaN images are equal bytes but no success.
bool bit_identical(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b) {
  Image x(int(a.size()), 1), y(int(b.size()), 1);
  x.pixels = a;
  y.pixels = b;
  return strata::bit_identical(x, y);
}

RenderSettings with_skipping(RenderSettings settings, bool skipping) {
  settings.skipping = skipping;
  return settings;
}

// Renders every brick of a `bricks`-way partition (1: the whole volume, the unbricked pipeline) for
// the given eyes with and without skipping; returns {samples with, samples without}.
std::pair<uint64_t, uint64_t> expect_lossless(const Scene& scene, int bricks, std::span<const CameraRays> eyes) {
  Volume volume = make_volume(scene);
  RayCaster caster(testing::test_device(), scene.transfer_function);
  std::vector<Rect> footprints(eyes.size(), Rect{0, 0, scene.width, scene.height});
  BrickPartition partition = BrickPartition::build(volume, scene.transfer_function, bricks);
  uint64_t samples[2] = {0, 0};
  for (const Brick& brick : partition.bricks()) {
    BrickRegion region = bricks == 1 ? whole_volume_region(volume) : brick_region(volume, brick.lo, brick.hi);
    int handle = caster.add_brick(volume, region);
    std::vector<PartialImage> images[2];
    for (int on = 0; on < 2; ++on) {
      FrameTimings timings;
      images[on] = caster.render_partials(handle, eyes, scene.width, scene.height, footprints,
                                          with_skipping(scene.render, on == 1), &timings);
      samples[on] += timings.samples;
    }
    for (std::size_t e = 0; e < eyes.size(); ++e)
      EXPECT_TRUE(bit_identical(images[0][e].pixels, images[1][e].pixels)) << "brick " << brick.id << ", eye " << e;
  }
  return {samples[1], samples[0]};
}

Scene sparse_scene() {
  Scene scene = load_scene_file(std::filesystem::path(STRATA_SOURCE_DIR) / "scenes/sparse.json");
  scene.width = scene.height = 96;
  return scene;
}

TEST_F(Skipping, SparseSceneIsBitIdentical) {
  Scene scene = sparse_scene();
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  auto [with, without] = expect_lossless(scene, 1, std::span(&rays, 1));
  std::printf("sparse: %llu samples with skipping, %llu without\n", (unsigned long long)with,
              (unsigned long long)without);
  EXPECT_LT(double(with), 0.6 * double(without)) << "skipping should pass most of the empty space";
}

TEST_F(Skipping, SparseSceneWithoutTerminationIsBitIdentical) {
  Scene scene = sparse_scene();
  scene.render.ert_transmittance = 0.0;
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  expect_lossless(scene, 1, std::span(&rays, 1));
}

TEST_F(Skipping, MarschnerLobbIsBitIdentical) {
  Scene scene = testing::marschner_lobb_scene(64, 96);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  auto [with, without] = expect_lossless(scene, 1, std::span(&rays, 1));
  EXPECT_LT(with, without);
}

TEST_F(Skipping, BricksAreBitIdentical) {
  Scene scene = testing::marschner_lobb_scene(48, 64);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  expect_lossless(scene, 5, std::span(&rays, 1));
  Scene sparse = sparse_scene();
  sparse.width = sparse.height = 64;
  CameraRays sparse_rays = camera_rays(sparse.camera, sparse.width, sparse.height);
  auto [with, without] = expect_lossless(sparse, 3, std::span(&sparse_rays, 1));
  EXPECT_LT(with, without);
}

TEST_F(Skipping, StereoPairOfBricksIsBitIdentical) {
  Scene scene = sparse_scene();
  scene.width = scene.height = 64;
  StereoSettings stereo;
  stereo.mode = StereoMode::side_by_side;
  StereoPair pair = stereo_pair(scene.camera, scene.width, scene.height, stereo);
  CameraRays eyes[] = {pair.left, pair.right};
  expect_lossless(scene, 1, eyes);
  expect_lossless(scene, 2, eyes);
}

TEST_F(Skipping, PreintegratedBricksAreBitIdentical) {
  Scene scene = testing::marschner_lobb_scene(48, 64);
  scene.render.preintegration = true;
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  auto [with, without] = expect_lossless(scene, 3, std::span(&rays, 1));
  EXPECT_LT(with, without);
}

// An eye inside the volume, in empty space: rays start in an empty cell.
TEST_F(Skipping, EyeInsideEmptySpaceIsBitIdentical) {
  Scene scene = sparse_scene();
  scene.camera.eye = {0.9, -0.8, 0.7};
  scene.width = scene.height = 64;
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  expect_lossless(scene, 1, std::span(&rays, 1));
}

}  // namespace
}  // namespace strata
