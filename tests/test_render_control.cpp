// The caller's controls over a MultiDeviceRenderer, and the ray caster's one submission per device:
// a render cancelled from another thread throws Cancelled and leaves the renderer as it was (the next
// render is bit-identical to one never cancelled); on_upload counts every burst of uploads up to its
// total, one call at a time; a batch of bricks in one submission equals the bricks one at a time.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>

#include <strata/composite/composite.hpp>
#include <strata/core/errors.hpp>
#include <strata/core/volume_generators.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/io/volume_sequence.hpp>
#include <strata/partition/screen_footprint.hpp>
#include <strata/partition/visibility_order.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/render/ray_caster.hpp>
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::blobs_scene;

MultiDeviceOptions with(int devices, int bricks_per_device, Partition partition, Residency residency) {
  MultiDeviceOptions options;
  options.devices = devices;
  options.bricks_per_device = bricks_per_device;
  options.partition = partition;
  options.residency = residency;
  return options;
}

std::vector<int> all_steps(int steps) {
  std::vector<int> list;
  for (int t = 0; t < steps; ++t) list.push_back(t);
  return list;
}

// The steps rendered and composited in visibility order; `on_frame` sees each frame first.
std::vector<Image> play(MultiDeviceRenderer& renderer, const Scene& scene, const Volume& description,
                        std::span<const int> steps, const std::function<void()>& on_frame = {}) {
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  std::vector<int> order = visibility_order(renderer.partition(), description, scene.camera);
  std::vector<Image> images(steps.size());
  renderer.render_steps(steps, std::span(&rays, 1), scene.width, scene.height, scene.render,
                        [&](std::size_t i, MultiDeviceFrame&& frame) {
                          if (on_frame) on_frame();
                          std::vector<const PartialImage*> ordered;
                          for (int brick : order) ordered.push_back(&frame.partials[std::size_t(brick)]);
                          images[i] = composite_front_to_back(ordered, scene.width, scene.height);
                        });
  return images;
}

// Sets a cancel flag from its own thread when asked, and returns once it is set.
class Canceller {
 public:
  explicit Canceller(std::atomic<bool>& flag) : flag_(flag), thread_([this] { run(); }) {}
  ~Canceller() {
    ask();
    thread_.join();
  }
  void cancel_now() {
    ask();
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return done_; });
  }

 private:
  void ask() {
    std::lock_guard lock(mutex_);
    asked_ = true;
    changed_.notify_all();
  }
  void run() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return asked_; });
    flag_ = true;
    done_ = true;
    changed_.notify_all();
  }

  std::atomic<bool>& flag_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool asked_ = false, done_ = false;
  std::thread thread_;
};

enum class CancelAt { second_frame, first_upload_of_playback };

// The flag is set from another thread: while the second frame is delivered, so the later frames see
// it whichever device renders them; or by on_upload at the first upload of the playback, after a
// brick of a step (on the async uploader, or on the device's thread mid-step when streaming). Then
// the same renderer plays every step again.
void expect_a_cancel_leaves_the_renderer_as_it_was(MultiDeviceOptions options, const std::string& what,
                                                  CancelAt at) {
  Scene scene = blobs_scene(12);
  VolumeSequence sequence(scene);
  std::vector<int> steps = all_steps(sequence.steps());
  MultiDeviceRenderer uncancelled(testing::test_instance(), sequence, scene.transfer_function, options);
  std::vector<Image> expected = play(uncancelled, scene, sequence.description(), steps);
  std::atomic<bool> cancel = false, playing = false;
  options.cancel = &cancel;
  if (at == CancelAt::first_upload_of_playback)
    options.on_upload = [&](int, int) {
      if (playing) cancel = true;
    };
  MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, options);
  std::size_t delivered = 0;
  {
    Canceller canceller(cancel);
    auto on_frame = [&] {
      if (++delivered == 2 && at == CancelAt::second_frame) canceller.cancel_now();
    };
    playing = true;
    EXPECT_THROW(play(renderer, scene, sequence.description(), steps, on_frame), Cancelled) << what;
    playing = false;
  }
  EXPECT_LT(delivered, steps.size()) << what;
  cancel = false;
  std::vector<Image> again = play(renderer, scene, sequence.description(), steps);
  for (std::size_t t = 0; t < steps.size(); ++t) EXPECT_EQ(again[t].pixels, expected[t].pixels) << what << ", step " << t;
}

// Calls of on_upload, and whether two ever overlapped.
struct UploadCalls {
  std::vector<std::pair<int, int>> calls;
  std::atomic<int> inside = 0;
  std::atomic<bool> overlapped = false;
  std::function<void(int, int)> callback() {
    return [this](int done, int total) {
      if (inside.fetch_add(1) != 0) overlapped = true;
      calls.emplace_back(done, total);
      inside.fetch_sub(1);
    };
  }
};

// Every report has done <= total, done counts up by one within a burst (or stays, when a burst is
// cut short), and the last report is a complete burst.
void expect_bursts_reach_their_totals(const UploadCalls& uploads, const std::string& what) {
  ASSERT_FALSE(uploads.calls.empty()) << what;
  EXPECT_FALSE(uploads.overlapped) << what;
  int previous = 0;
  for (auto [done, total] : uploads.calls) {
    EXPECT_LE(done, total) << what;
    EXPECT_TRUE(done == previous + 1 || done == 1 || done == previous) << what << ": " << previous << " then " << done;
    previous = done;
  }
  EXPECT_EQ(uploads.calls.back().first, uploads.calls.back().second) << what;
}

using MultiDeviceCancel = testing::VulkanTest;
using MultiDeviceUploadProgress = testing::VulkanTest;
using MultiDeviceBatch = testing::VulkanTest;

TEST_F(MultiDeviceCancel, CancelledMidPlaybackThenPlayedAgainIsBitIdentical) {
  MultiDeviceOptions time = with(3, 1, Partition::time, Residency::async);
  time.prefetch = 1;
  for (CancelAt at : {CancelAt::second_frame, CancelAt::first_upload_of_playback}) {
    std::string when = at == CancelAt::second_frame ? " at the second frame" : " at the first upload";
    expect_a_cancel_leaves_the_renderer_as_it_was(with(2, 2, Partition::bricks, Residency::async), "bricks, async" + when, at);
    expect_a_cancel_leaves_the_renderer_as_it_was(with(1, 2, Partition::bricks, Residency::stream), "stream" + when, at);
    expect_a_cancel_leaves_the_renderer_as_it_was(time, "time, async" + when, at);
  }
}

// The async uploader sees the flag after the frame that started it has returned: it stops after one
// brick of its step, and the next frame, the flag cleared, must neither fail on that cancelled
// prefetch nor show the step half uploaded. The upload callback holds the uploader until the frame is
// back, so the order is certain.
TEST_F(MultiDeviceCancel, APrefetchCancelledAfterItsFrameIsNoFailureOfTheNext) {
  Scene scene = blobs_scene(8);
  VolumeSequence sequence(scene);
  MultiDeviceOptions options = with(1, 2, Partition::bricks, Residency::async);
  MultiDeviceRenderer uncancelled(testing::test_instance(), sequence, scene.transfer_function, options);
  std::vector<Image> expected = play(uncancelled, scene, sequence.description(), all_steps(sequence.steps()));
  std::atomic<bool> cancel = false;
  std::mutex mutex;
  std::condition_variable changed;
  bool armed = false, frame_back = false, gave_up = false;
  options.cancel = &cancel;
  options.on_upload = [&](int done, int total) {
    std::unique_lock lock(mutex);
    if (!armed) return;
    if (!cancel) {
      changed.wait(lock, [&] { return frame_back; });
      cancel = true;
    } else if (done == total) {
      gave_up = true;  // the report of the abandoned rest
      changed.notify_all();
    }
  };
  MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, options);
  armed = true;
  // Slots hold steps 0-2 from start-up: step 1's frame prefetches step 3 into step 0's slot.
  std::vector<int> step_1 = {1};
  play(renderer, scene, sequence.description(), step_1);
  {
    std::unique_lock lock(mutex);
    frame_back = true;
    changed.notify_all();
    changed.wait(lock, [&] { return gave_up; });
    armed = false;
  }
  cancel = false;
  std::vector<Image> again = play(renderer, scene, sequence.description(), all_steps(sequence.steps()));
  for (std::size_t t = 0; t < again.size(); ++t) EXPECT_EQ(again[t].pixels, expected[t].pixels) << "step " << t;
}

TEST_F(MultiDeviceCancel, ACancelledStaticFrameThenTheNextIsBitIdentical) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  std::atomic<bool> cancel = false;
  MultiDeviceOptions options = with(3, 2, Partition::bricks, Residency::automatic);
  MultiDeviceRenderer uncancelled(testing::test_instance(), volume, scene.transfer_function, options);
  MultiDeviceFrame expected = uncancelled.render(rays, scene.width, scene.height, scene.render);
  options.cancel = &cancel;
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  cancel = true;
  EXPECT_THROW(renderer.render(rays, scene.width, scene.height, scene.render), Cancelled);
  EXPECT_EQ(renderer.dispatches(), 0);
  cancel = false;
  MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
  ASSERT_EQ(frame.partials.size(), expected.partials.size());
  for (std::size_t b = 0; b < frame.partials.size(); ++b) {
    EXPECT_EQ(frame.partials[b].rect, expected.partials[b].rect) << b;
    EXPECT_EQ(frame.partials[b].pixels, expected.partials[b].pixels) << b;
  }
}

TEST_F(MultiDeviceCancel, ACancelledStartUpThrowsFromTheConstructor) {
  Scene scene = blobs_scene(3);
  VolumeSequence sequence(scene);
  std::atomic<bool> cancel = true;
  MultiDeviceOptions options = with(2, 1, Partition::bricks, Residency::cache);
  options.cancel = &cancel;
  EXPECT_THROW(MultiDeviceRenderer(testing::test_instance(), sequence, scene.transfer_function, options), Cancelled);
}

TEST_F(MultiDeviceUploadProgress, StartUpReportsEveryBrickUploadAgainstTheWholeTotal) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  Volume volume = make_volume(scene);
  UploadCalls uploads;
  MultiDeviceOptions options = with(4, 2, Partition::bricks, Residency::automatic);
  options.on_upload = uploads.callback();
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  const int bricks = renderer.uploads();
  ASSERT_EQ(uploads.calls.size(), std::size_t(bricks));
  for (int i = 0; i < bricks; ++i) EXPECT_EQ(uploads.calls[std::size_t(i)], std::pair(i + 1, bricks));
  EXPECT_FALSE(uploads.overlapped);
  // A static volume's frames upload nothing.
  renderer.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render);
  EXPECT_EQ(uploads.calls.size(), std::size_t(bricks));
}

TEST_F(MultiDeviceUploadProgress, PlaybackReachesTheTotalOfEveryBurst) {
  Scene scene = blobs_scene(6);
  VolumeSequence sequence(scene);
  MultiDeviceOptions time = with(2, 1, Partition::time, Residency::async);
  time.prefetch = 1;
  for (auto [options, what] : {std::pair{with(2, 2, Partition::bricks, Residency::stream), "bricks, stream"},
                               std::pair{with(1, 1, Partition::bricks, Residency::async), "async"},
                               std::pair{time, "time, async"}}) {
    UploadCalls uploads;
    options.on_upload = uploads.callback();
    std::size_t after_start_up = 0;
    {
      MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, options);
      after_start_up = uploads.calls.size();
      play(renderer, scene, sequence.description(), all_steps(sequence.steps()));
    }  // the async uploaders are done once the renderer is gone
    EXPECT_GT(uploads.calls.size(), after_start_up) << what;
    expect_bursts_reach_their_totals(uploads, what);
  }
}

TEST_F(MultiDeviceBatch, BricksInOneSubmissionEqualBricksOneAtATime) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  Volume volume = make_volume(scene);
  BrickPartition partition = BrickPartition::build(volume, scene.transfer_function, 5);
  RayCaster caster(testing::test_device(), scene.transfer_function);
  std::vector<int> handles;
  for (const Brick& brick : partition.bricks())
    handles.push_back(caster.add_brick(volume, brick_region(volume, brick.lo, brick.hi)));
  Camera right = scene.camera;
  right.eye.x += 0.3;
  const std::vector<CameraRays> eyes = {camera_rays(scene.camera, scene.width, scene.height),
                                        camera_rays(right, scene.width, scene.height)};
  for (std::size_t eye_count : {1u, 2u}) {
    std::span<const CameraRays> these(eyes.data(), eye_count);
    std::vector<std::vector<Rect>> footprints;
    std::vector<BrickJob> jobs;
    for (std::size_t b = 0; b < handles.size(); ++b) {
      auto [lo, hi] = partition.world_bounds(int(b), volume);
      std::vector<Rect>& rects = footprints.emplace_back();
      for (const CameraRays& rays : these) rects.push_back(screen_footprint(rays, scene.width, scene.height, lo, hi));
    }
    for (std::size_t b = 0; b < handles.size(); ++b) jobs.push_back({handles[b], 0, footprints[b]});
    const int dispatches = caster.dispatches();
    FrameTimings batch_timings;
    auto batch = caster.render_bricks(jobs, these, scene.width, scene.height, scene.render, &batch_timings);
    EXPECT_EQ(caster.dispatches() - dispatches, int(handles.size()));
    uint64_t samples = 0;
    for (std::size_t b = 0; b < handles.size(); ++b) {
      FrameTimings timings;
      auto alone = caster.render_partials(handles[b], these, scene.width, scene.height, footprints[b], scene.render,
                                          &timings);
      samples += timings.samples;
      ASSERT_EQ(batch[b].size(), eye_count);
      for (std::size_t eye = 0; eye < eye_count; ++eye) {
        EXPECT_EQ(batch[b][eye].rect, alone[eye].rect) << b << " " << eye;
        EXPECT_EQ(batch[b][eye].pixels, alone[eye].pixels) << b << " " << eye;
      }
    }
    EXPECT_EQ(batch_timings.samples, samples);
  }
}

}  // namespace
}  // namespace strata
