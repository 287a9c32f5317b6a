// Time-varying volumes on the transfer queue: every residency mode and both partitions give the same
// frames, the blobs generator matches its analytic form and the CPU reference, an async ring much
// smaller than the sequence never shows a torn or stale step, and memory budgets fail clearly.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/reference/reference_renderer.hpp>
#include "test_scenes.hpp"
#include <strata/partition/visibility_order.hpp>
#include <strata/core/volume_generators.hpp>
#include <strata/io/volume_sequence.hpp>
#include <strata/render/ray_caster.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::blobs_scene;
using testing::compare;

// Every step of the sequence rendered under `options`, composited in visibility order.
std::vector<Image> play(const Scene& scene, const VolumeSequence& sequence, MultiDeviceOptions options,
                        std::vector<int> steps = {}) {
  if (steps.empty())
    for (int t = 0; t < sequence.steps(); ++t) steps.push_back(t);
  MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, options);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  std::vector<int> order = visibility_order(renderer.partition(), sequence.description(), scene.camera);
  std::vector<Image> images(steps.size());
  renderer.render_steps(steps, std::span(&rays, 1), scene.width, scene.height, scene.render,
                        [&](std::size_t i, MultiDeviceFrame&& frame) {
                          EXPECT_EQ(frame.step, steps[i]);
                          std::vector<const PartialImage*> ordered;
                          for (int brick : order) ordered.push_back(&frame.partials[std::size_t(brick)]);
                          images[i] = composite_front_to_back(ordered, scene.width, scene.height);
                        });
  return images;
}

MultiDeviceOptions with(Residency residency, int devices = 1, Partition partition = Partition::bricks) {
  MultiDeviceOptions options;
  options.devices = devices;
  options.residency = residency;
  options.partition = partition;
  return options;
}

void expect_same_frames(const std::vector<Image>& a, const std::vector<Image>& b, double tolerance,
                        const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t t = 0; t < a.size(); ++t) EXPECT_LE(compare(a[t], b[t]).max_abs, tolerance) << what << ", step " << t;
}

using TimeVarying = testing::VulkanTest;

TEST_F(TimeVarying, EveryResidencyAndPartitionGivesTheSameFrames) {
  Scene scene = blobs_scene(7);
  VolumeSequence sequence(scene);
  std::vector<Image> cache = play(scene, sequence, with(Residency::cache));
  // The steps differ from each other, or the comparisons below would prove nothing.
  EXPECT_GT(compare(cache[0], cache[3]).max_abs, 0.05);
  expect_same_frames(cache, play(scene, sequence, with(Residency::stream)), 0.0, "stream");
  expect_same_frames(cache, play(scene, sequence, with(Residency::async)), 0.0, "async");
  expect_same_frames(cache, play(scene, sequence, with(Residency::async, 2, Partition::time)), 0.0, "time, async");
  expect_same_frames(cache, play(scene, sequence, with(Residency::cache, 3, Partition::time)), 0.0, "time, cache");
  // Bricks add up in another order of floating-point operations: equal within rounding.
  MultiDeviceOptions bricks = with(Residency::async, 3);
  bricks.bricks_per_device = 2;
  expect_same_frames(cache, play(scene, sequence, bricks), 1e-5, "bricks, async");
}

TEST_F(TimeVarying, PlaybackLoopsAndTheAsyncRingWrapsAround) {
  Scene scene = blobs_scene(4);
  VolumeSequence sequence(scene);
  std::vector<int> steps = {0, 1, 2, 3, 0, 1, 3, 2, 2};  // out of order too: a miss uploads inline
  std::vector<Image> cache = play(scene, sequence, with(Residency::cache), steps);
  expect_same_frames(cache, play(scene, sequence, with(Residency::async), steps), 0.0, "async");
  expect_same_frames(cache, play(scene, sequence, with(Residency::stream), steps), 0.0, "stream");
}

// A torn step (slabs of two steps in one image) or a stale one (the previous step in the slot) would
// differ from the same step rendered alone. Tiny staging slots make every step dozens of slabs, and a
// two-slot ring makes the uploader overwrite the slot the renderer read one frame before.
TEST_F(TimeVarying, AsyncRingRacingTheRenderNeverShowsATornOrStaleStep) {
  Scene scene = blobs_scene(24, {40, 36, 48});
  VolumeSequence sequence(scene);
  MultiDeviceOptions racing = with(Residency::async, 2);
  racing.prefetch = 1;
  racing.staging_slot_bytes = 4096;  // one 40 x 36 slice of R16 texels per slab
  std::vector<Image> async = play(scene, sequence, racing);
  std::vector<Image> alone = play(scene, sequence, with(Residency::stream));
  expect_same_frames(alone, async, 1e-5, "async racing");
  for (std::size_t t = 1; t < async.size(); ++t) EXPECT_GT(compare(async[t - 1], async[t]).max_abs, 1e-3) << t;
}

TEST_F(TimeVarying, UploadsGoInSlabsThroughTheStagingRing) {
  Scene scene = blobs_scene(2);
  VolumeSequence sequence(scene);
  RayCaster caster(testing::test_device(), scene.transfer_function, RayCastProgram::emission_absorption,
                   VolumeStorage::filter_exact, 8 * 40 * 36 * 2);  // eight slices per slab
  int brick = caster.add_brick(sequence.description(), whole_volume_region(sequence.description()), 2);
  caster.upload(brick, 0, *sequence.load(0));
  caster.upload(brick, 1, *sequence.load(1));
  // Each upload is 32 / 8 slabs of texels, then one of the slot's occupancy grid (8^3-voxel cells,
  // one byte each: 5 x 5 x 4) for empty-space skipping.
  EXPECT_EQ(caster.upload_stats().slabs, 2 * (32 / 8 + 1));
  EXPECT_EQ(caster.upload_stats().bytes, std::size_t(2) * (40 * 36 * 32 * 2 + 5 * 5 * 4));
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  Rect whole{0, 0, scene.width, scene.height};
  PartialImage one = std::move(caster.render_partials(brick, 1, std::span(&rays, 1), scene.width, scene.height,
                                                      std::span(&whole, 1), scene.render)
                                   .front());
  RayCaster fresh(testing::test_device(), *sequence.load(1), scene.transfer_function);
  Image expected = fresh.render(rays, scene.width, scene.height, scene.render);
  EXPECT_EQ(one.pixels, expected.pixels);
}

TEST_F(TimeVarying, BlobFramesMatchTheCpuReference) {
  Scene scene = blobs_scene(8);
  VolumeSequence sequence(scene);
  std::vector<int> chosen = {0, 3, 6};
  std::vector<Image> frames = play(scene, sequence, with(Residency::async), chosen);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    Image reference = render_reference(*sequence.load(chosen[i]), scene.transfer_function, rays, scene.width,
                                       scene.height, scene.render);
    EXPECT_LT(compare(frames[i], reference).max_abs, 1e-4) << "step " << chosen[i];
  }
}

TEST(BlobsGenerator, VoxelsHoldTheAnalyticSignalOfTheirStep) {
  Scene scene = blobs_scene(5, {12, 10, 8});
  scene.volume.type = VoxelType::float32;
  VolumeSequence sequence(scene);
  for (int t : {0, 2, 4}) {
    std::shared_ptr<const Volume> v = sequence.load(t);
    for (int k = 0; k < 8; k += 3)
      for (int j = 0; j < 10; j += 3)
        for (int i = 0; i < 12; i += 3) {
          glm::dvec3 p(-1.0 + 2.0 * (i + 0.5) / 12, -1.0 + 2.0 * (j + 0.5) / 10, -1.0 + 2.0 * (k + 0.5) / 8);
          EXPECT_NEAR(v->normalized(std::size_t(i), std::size_t(j), std::size_t(k)), blobs(p, t / 5.0), 1e-6);
        }
  }
  EXPECT_NEAR(blobs({0.5, 0.0, 0.0}, 0.0), 1.0, 1e-12);  // the first blob's centre at phase 0
}

TEST(ResidencyPlan, ChoosesCacheWhenEveryStepFitsAndShrinksTheRingOtherwise) {
  constexpr std::uint64_t MiB = 1u << 20;
  ResidencyPlan automatic = plan_residency(Residency::automatic, 2, 10, 10 * MiB, 200 * MiB, 0);
  EXPECT_EQ(automatic.mode, Residency::cache);
  EXPECT_EQ(automatic.slots, 10);
  ResidencyPlan big = plan_residency(Residency::automatic, 2, 100, 10 * MiB, 200 * MiB, 0);
  EXPECT_EQ(big.mode, Residency::async);
  EXPECT_EQ(big.slots, 3);
  ResidencyPlan tight = plan_residency(Residency::async, 4, 100, 10 * MiB, 25 * MiB, 0);
  EXPECT_EQ(tight.slots, 2);
  EXPECT_NE(tight.note.find("2 slots"), std::string::npos) << tight.note;
  EXPECT_EQ(plan_residency(Residency::async, 4, 100, 10 * MiB, 15 * MiB, 0).mode, Residency::stream);
  EXPECT_EQ(plan_residency(Residency::stream, 4, 100, 10 * MiB, 15 * MiB, 0).slots, 1);
  try {
    plan_residency(Residency::cache, 2, 100, 10 * MiB, 200 * MiB, 3);
    FAIL() << "cache beyond the budget was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--residency cache"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("device 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(plan_residency(Residency::stream, 2, 100, 10 * MiB, 9 * MiB, 0), InputError);
}

TEST(TimePartition, EveryStepBelongsToExactlyOneDeviceOfOneRankInOrder) {
  for (int steps : {1, 5, 7, 16})
    for (int ranks : {1, 2, 3})
      for (int devices : {1, 2, 3}) {
        int next = 0;  // ranges are contiguous and in rank-major, device-minor order
        for (int r = 0; r < ranks; ++r)
          for (int d = 0; d < devices; ++d) {
            auto [first, last] = time_partition_range(steps, r, ranks, d, devices);
            EXPECT_EQ(first, next) << steps << " steps, rank " << r << ", device " << d;
            EXPECT_LE(last - first, (steps + ranks * devices - 1) / (ranks * devices) + 1);
            next = last;
          }
        EXPECT_EQ(next, steps);
      }
}

TEST_F(TimeVarying, DeviceMemoryBudgetTooSmallForOneStepIsAClearError) {
  Scene scene = blobs_scene(3);
  VolumeSequence sequence(scene);
  MultiDeviceOptions options = with(Residency::async);
  options.device_memory = 1000;  // bytes; one step is 92 KB
  try {
    MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, options);
    FAIL() << "the budget was not checked";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--device-memory"), std::string::npos) << e.what();
  }
  options.devices = 2;  // more devices, smaller bricks: still refused, never a crash
  EXPECT_THROW(MultiDeviceRenderer(testing::test_instance(), sequence, scene.transfer_function, options), InputError);
}

TEST(StepPattern, FormatsOneIntegerConversion) {
  EXPECT_EQ(format_step_pattern("steps/t%03d.raw", 7), "steps/t007.raw");
  EXPECT_EQ(format_step_pattern("a%%b%d", 12), "a%b12");
  EXPECT_EQ(format_step_pattern("%5d|", 3), "    3|");
  EXPECT_EQ(format_step_pattern("%-3d|", 3), "3  |");
  for (const char* bad : {"none.raw", "%d_%d.raw", "%s.raw", "%5.2f", "%", "%123d"})
    EXPECT_THROW(format_step_pattern(bad, 1), std::invalid_argument) << bad;
}

}  // namespace
}  // namespace strata
