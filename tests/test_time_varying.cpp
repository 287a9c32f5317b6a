// Time-varying volumes on the transfer queue: every residency mode and both partitions give the same
// frames, the blobs generator matches its analytic form and the CPU reference, an async ring much
// smaller than the sequence never shows a torn or stale step, and memory budgets fail clearly.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <thread>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/reference/reference_renderer.hpp>
#include "test_files.hpp"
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

TEST_F(TimeVarying, ClippedFramesAreTheSameUnderEveryPartition) {
  Scene scene = blobs_scene(4);
  scene.render.clip.planes = {{{1.0, 0.3, 0.0}, 0.0}};
  scene.render.clip.crop = CropBox{glm::dvec3(-100.0), {100.0, 100.0, 0.25 * scene.spacing.z * 32}};
  VolumeSequence sequence(scene);
  auto clipped = [&](MultiDeviceOptions options) {
    options.clip = scene.render.clip;
    return options;
  };
  std::vector<Image> cache = play(scene, sequence, clipped(with(Residency::cache)));
  Scene whole = scene;
  whole.render.clip = {};
  EXPECT_GT(compare(cache[1], play(whole, sequence, with(Residency::cache))[1]).max_abs, 0.05) << "the clip cuts";
  expect_same_frames(cache, play(scene, sequence, clipped(with(Residency::async, 2, Partition::time))), 0.0, "time");
  MultiDeviceOptions bricks = clipped(with(Residency::async, 3));
  bricks.bricks_per_device = 2;
  expect_same_frames(cache, play(scene, sequence, bricks), 1e-5, "bricks, async");
  MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, bricks);
  int clipped_bricks = 0;
  for (int id = 0; id < 6; ++id) clipped_bricks += renderer.brick_clipped(id);
  EXPECT_GT(clipped_bricks, 0);
  EXPECT_LE(renderer.uploads(), (6 - clipped_bricks) * renderer.residency().slots) << "clipped bricks upload nothing";
}

// A renderer that changes its clipping between playbacks (MultiDeviceRenderer::set_clip) plays the
// frames of a renderer made for the new clipping, under the async ring.
TEST_F(TimeVarying, AnotherClippingPlaysAsARendererMadeForIt) {
  Scene scene = blobs_scene(5);
  VolumeSequence sequence(scene);
  MultiDeviceOptions options = with(Residency::async, 2);
  options.bricks_per_device = 3;
  Clipping first, second;
  first.planes = {{{1.0, 0.0, 0.0}, 0.2}};
  second.planes = {{{-1.0, 0.0, 0.0}, 0.2}};
  options.clip = first;
  MultiDeviceRenderer changed(testing::test_instance(), sequence, scene.transfer_function, options);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  std::vector<int> order = visibility_order(changed.partition(), sequence.description(), scene.camera);
  auto frames = [&](MultiDeviceRenderer& renderer, const Clipping& clip) {
    scene.render.clip = clip;
    std::vector<Image> images;
    for (int t = 0; t < sequence.steps(); ++t) {
      MultiDeviceFrame frame = renderer.render_step(t, std::span(&rays, 1), scene.width, scene.height, scene.render);
      std::vector<const PartialImage*> ordered;
      for (int brick : order) ordered.push_back(&frame.partials[std::size_t(brick)]);
      images.push_back(composite_front_to_back(ordered, scene.width, scene.height));
    }
    return images;
  };
  const std::vector<Image> before = frames(changed, first);
  ASSERT_TRUE(changed.set_clip(second));
  const std::vector<Image> after = frames(changed, second);
  options.clip = second;
  MultiDeviceRenderer made(testing::test_instance(), sequence, scene.transfer_function, options);
  expect_same_frames(after, frames(made, second), 0.0, "the second clipping");
  EXPECT_GT(compare(after[2], before[2]).max_abs, 0.05) << "the clippings differ";
  ASSERT_TRUE(changed.set_clip(first));
  expect_same_frames(frames(changed, first), before, 0.0, "the first clipping again");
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

// The application's step t, in memory of its own that the volume handed out borrows; the pointer owns
// that memory, so it lives as long as the sequence or a renderer holds the step.
std::shared_ptr<const Volume> borrowed_step(const Scene& scene, int t) {
  struct Step {
    Volume memory, borrowed;
  };
  auto step = std::make_shared<Step>();
  step->memory = generate_volume(scene.volume, scene.spacing, t);  // stands in for the application's array
  const Volume& m = step->memory;
  step->borrowed = borrow_volume(m.data.data(), m.dims, m.type, m.spacing, m.value_range);
  return std::shared_ptr<const Volume>(step, &step->borrowed);
}

VolumeSequence callback_sequence(const Scene& scene, VolumeSequence::StepSource source) {
  return VolumeSequence(generate_volume(scene.volume, scene.spacing, 0), scene.volume.steps, std::move(source));
}

TEST_F(TimeVarying, ACallbackSequenceRendersTheFramesOfTheSameStepsGenerated) {
  for (VoxelType type : {VoxelType::uint8, VoxelType::float32}) {
    Scene scene = blobs_scene(5);
    scene.volume.type = type;
    VolumeSequence generated(scene);
    VolumeSequence callback = callback_sequence(scene, [&](int t) { return borrowed_step(scene, t); });
    EXPECT_EQ(callback.steps(), 5);
    for (MultiDeviceOptions options :
         {with(Residency::cache), with(Residency::async, 3), with(Residency::stream, 2, Partition::time)}) {
      std::vector<Image> expected = play(scene, generated, options);
      EXPECT_GT(compare(expected[0], expected[2]).max_abs, 0.05);
      std::vector<Image> frames = play(scene, callback, options);
      for (std::size_t t = 0; t < frames.size(); ++t)
        EXPECT_TRUE(bit_identical(frames[t], expected[t])) << to_string(type) << ", step " << t;
    }
  }
}

TEST_F(TimeVarying, ACallbackStepOfOtherDimsIsRefusedNamingTheStep) {
  Scene scene = blobs_scene(4);
  Scene flat = blobs_scene(4, {40, 36, 16});
  VolumeSequence sequence = callback_sequence(scene, [&](int t) { return borrowed_step(t == 2 ? flat : scene, t); });
  EXPECT_NO_THROW(sequence.load(1));
  EXPECT_EQ(testing::error_of([&] { sequence.load(2); }),
            "VolumeSequence: time step 2 from the callback is 40x36x16 uint8, but the sequence is 40x36x32 uint8");
  EXPECT_THROW(play(scene, sequence, with(Residency::async)), InputError);
}

TEST(TimeVaryingCallback, StepsThatDoNotMatchTheDescriptionAreRefusedNamingTheStep) {
  Scene scene = blobs_scene(3, {6, 5, 4});
  scene.volume.type = VoxelType::float32;
  auto nan_at = [&](int t) {
    Volume v = generate_volume(scene.volume, scene.spacing, t);
    float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(v.data.data() + 4 * v.index(1, 2, 3), &nan, 4);
    return std::make_shared<const Volume>(std::move(v));
  };
  EXPECT_EQ(testing::error_of([&] { callback_sequence(scene, nan_at).load(1); }),
            "VolumeSequence: time step 1 from the callback: voxel (1, 2, 3) is NaN; Strata rejects non-finite voxels");
  auto null = [](int) { return std::shared_ptr<const Volume>(); };
  EXPECT_EQ(testing::error_of([&] { callback_sequence(scene, null).load(2); }),
            "VolumeSequence: time step 2 from the callback is null");
  auto stretched = [&](int t) {
    Volume v = generate_volume(scene.volume, scene.spacing, t);
    v.spacing.z *= 2.0;
    return std::make_shared<const Volume>(std::move(v));
  };
  std::string spacing = testing::error_of([&] { callback_sequence(scene, stretched).load(0); });
  EXPECT_EQ(spacing.rfind("VolumeSequence: time step 0 from the callback has spacing [", 0), 0u) << spacing;
  // The description itself: as borrow_volume checks a shape.
  Volume bad = generate_volume(scene.volume, scene.spacing, 0);
  bad.value_range = {1.0, 1.0};
  EXPECT_NE(testing::error_of([&] { VolumeSequence(bad, 3, null); }).find("VolumeSequence: value range [1, 1]"),
            std::string::npos);
  EXPECT_EQ(testing::error_of([&] { VolumeSequence(generate_volume(scene.volume, scene.spacing, 0), 0, null); }),
            "VolumeSequence: 0 time steps; it needs at least 1");
}

// load()'s cache holds for a callback as for files: a step asked for by many threads at once is
// provided once, and a step kept is not provided again.
TEST(TimeVaryingCallback, EachStepIsProvidedOnceWhileKept) {
  Scene scene = blobs_scene(8, {6, 5, 4});
  std::vector<std::atomic<int>> calls(8);
  VolumeSequence sequence = callback_sequence(scene, [&](int t) {
    ++calls[std::size_t(t)];
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // long enough for the threads to meet
    return borrowed_step(scene, t);
  });
  std::vector<std::thread> threads;
  std::vector<const std::byte*> seen(8);
  for (std::size_t i = 0; i < seen.size(); ++i)
    threads.emplace_back([&, i] { seen[i] = sequence.load(3)->voxels().data(); });
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(calls[3], 1);
  for (const std::byte* p : seen) EXPECT_EQ(p, seen[0]);
  for (int t : {4, 5, 3, 4}) sequence.load(t);
  EXPECT_EQ(calls[3] + calls[4] + calls[5], 3);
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
