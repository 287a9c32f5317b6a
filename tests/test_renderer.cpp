// strata::Renderer, the library's frame: what each of its paths must equal (the bricks composited by
// hand, a renderer made for the settings from the start, one process), and that a cancelled frame
// leaves it able to render the same image.
#include <atomic>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/composite/in_process_communicator.hpp>
#include <strata/core/errors.hpp>
#include <strata/core/image_difference.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/partition/visibility_order.hpp>
#include <strata/render/renderer.hpp>
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

class RendererTest : public testing::VulkanTest {};

Scene scene_for_tests() {
  Scene scene = testing::marschner_lobb_scene(24, 40);
  scene.render.ert_transmittance = 0.0;  // N bricks equal one only without termination
  return scene;
}

RendererOptions options_for(const Scene& scene, int devices) {
  RendererOptions options;
  options.devices = devices;
  options.settings = scene.render;
  return options;
}

TEST_F(RendererTest, AFrameIsTheBricksCompositedInVisibilityOrder) {
  const Scene scene = scene_for_tests();
  const Volume volume = make_volume(scene);
  Renderer renderer(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 3));
  const Frame frame = renderer.render(view_of(scene));
  ASSERT_EQ(frame.eyes.size(), 1u);

  MultiDeviceOptions devices{3, 1, std::nullopt};
  devices.reach = sample_reach(scene.render, volume.spacing);
  MultiDeviceRenderer by_hand(testing::test_instance(), volume, scene.transfer_function, devices);
  EXPECT_TRUE(bit_identical(frame.eyes[0], testing::composited(by_hand, scene, volume)));
  EXPECT_GT(frame.stats.samples, 0u);
}

TEST_F(RendererTest, SettingsThatReachFurtherEqualARendererMadeForThem) {
  Scene scene = scene_for_tests();
  const Volume volume = make_volume(scene);
  Renderer grown(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 2));
  grown.render(view_of(scene));  // linear: one ghost layer
  scene.render.filter = Filter::cubic;  // reads further past each brick: the bricks are made again
  scene.render.shading = true;
  Renderer made(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 2));
  EXPECT_TRUE(bit_identical(grown.render(view_of(scene)).eyes[0], made.render(view_of(scene)).eyes[0]));
}

TEST_F(RendererTest, ANewTransferFunctionEqualsARendererMadeWithIt) {
  const Scene scene = scene_for_tests();
  const Volume volume = make_volume(scene);
  const TransferFunction other({{0.0, glm::dvec3(0.0), 0.0}, {0.6, glm::dvec3(0.0), 0.0}, {1.0, {0.2, 0.9, 0.4}, 9.0}});
  Renderer changed(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 4));
  const Image before = changed.render(view_of(scene)).eyes[0];
  changed.set_transfer_function(other);
  Renderer made(testing::test_instance(), volume, other, options_for(scene, 4));
  const Image after = changed.render(view_of(scene)).eyes[0];
  EXPECT_TRUE(bit_identical(after, made.render(view_of(scene)).eyes[0]));
  EXPECT_FALSE(bit_identical(after, before));  // the check can fail
}

// A block of 1 in one corner of a volume of 0, in 16 bricks: bricks away from it hold only 0, so a
// transfer function opaque at 1 leaves them empty and one opaque at 0 fills them.
TEST_F(RendererTest, ANewTransferFunctionUploadsOnlyTheBricksItFills) {
  const Scene scene = scene_for_tests();
  Volume volume;
  volume.dims = glm::ivec3(24);
  volume.spacing = glm::dvec3(2.0 / 24);
  volume.data.assign(volume.voxel_count(), std::byte{0});
  for (int z = 16; z < 24; ++z)
    for (int y = 16; y < 24; ++y)
      for (int x = 12; x < 24; ++x) volume.data[volume.index(x, y, z)] = std::byte{255};
  const TransferFunction inside({{0.0, glm::dvec3(0.0), 0.0}, {0.5, glm::dvec3(0.0), 0.0}, {1.0, {1.0, 0.5, 0.2}, 8.0}});
  const TransferFunction warmer({{0.0, glm::dvec3(0.0), 0.0}, {0.5, glm::dvec3(0.0), 0.0}, {1.0, {0.9, 0.8, 0.1}, 4.0}});
  const TransferFunction outside({{0.0, {0.1, 0.3, 0.9}, 0.6}, {0.5, {0.1, 0.3, 0.9}, 0.6}, {1.0, glm::dvec3(1.0), 8.0}});
  RendererOptions options = options_for(scene, 2);
  options.bricks_per_device = 8;
  Renderer changed(testing::test_instance(), volume, inside, options);
  const View view = view_of(scene);
  const Image first = changed.render(view).eyes[0];
  const int uploads = changed.devices().uploads();
  const int empty = changed.devices().empty_bricks();
  ASSERT_GT(empty, 0) << "the scene must have empty bricks for this test";

  // With the same bricks empty, a new renderer builds the same partition, and the image is the same
  // bit for bit; otherwise its partition differs, and sort-last promises the image to 1e-5.
  auto render_like_a_new_renderer = [&](const TransferFunction& tf, bool same_partition) {
    Renderer made(testing::test_instance(), volume, tf, options);
    const Frame frame = changed.render(view);
    const Image fresh = made.render(view).eyes[0];
    if (same_partition) EXPECT_TRUE(bit_identical(frame.eyes[0], fresh));
    EXPECT_LE(image_difference(frame.eyes[0], fresh).max_abs, 1e-5);
    return frame;
  };
  changed.set_transfer_function(warmer);  // the same bricks empty: nothing uploads
  const Frame warm = render_like_a_new_renderer(warmer, true);
  EXPECT_FALSE(bit_identical(warm.eyes[0], first));
  EXPECT_EQ(warm.stats.uploaded_bytes, 0u);
  EXPECT_EQ(changed.devices().uploads(), uploads);
  EXPECT_EQ(changed.devices().empty_bricks(), empty);

  changed.set_transfer_function(outside);  // every brick shows: the empty ones upload, once each
  render_like_a_new_renderer(outside, false);
  EXPECT_EQ(changed.devices().empty_bricks(), 0);
  EXPECT_EQ(changed.devices().uploads(), uploads + empty);

  changed.set_transfer_function(inside);  // back: the filled bricks stay resident, skipped
  const Frame back = render_like_a_new_renderer(inside, true);
  EXPECT_TRUE(bit_identical(back.eyes[0], first));
  EXPECT_EQ(back.stats.uploaded_bytes, 0u);
  EXPECT_EQ(changed.devices().uploads(), uploads + empty);
  EXPECT_EQ(changed.devices().empty_bricks(), empty);
}

TEST_F(RendererTest, ACancelledFrameThrowsAndTheNextRendersTheSameImage) {
  const Scene scene = scene_for_tests();
  const Volume volume = make_volume(scene);
  Renderer renderer(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 2));
  const Image whole = renderer.render(view_of(scene)).eyes[0];
  renderer.cancel();
  EXPECT_THROW(renderer.render(view_of(scene)), Cancelled);
  EXPECT_TRUE(bit_identical(renderer.render(view_of(scene)).eyes[0], whole));
}

// Progress of the start-up uploads and of each frame; a cancel from another thread stops the playback
// (MultiDeviceCancel in test_render_control.cpp cancels mid-frame), and the next frame is whole.
TEST_F(RendererTest, ReportsProgressAndCancelsFromAnotherThread) {
  const Scene scene = scene_for_tests();
  const Volume volume = make_volume(scene);
  RendererOptions options = options_for(scene, 2);
  options.bricks_per_device = 4;
  int uploads_done = 0, uploads_total = 0, frames_done = 0;
  options.progress = [&](const ProgressEvent& event) {
    if (std::string(event.what) == "upload") uploads_done = event.done, uploads_total = event.total;
    if (std::string(event.what) == "frame") ++frames_done;
  };
  Renderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  EXPECT_GT(uploads_total, 0);
  EXPECT_EQ(uploads_done, uploads_total);  // start-up reports every brick
  const std::vector<int> steps{0, 0, 0};
  std::vector<Image> whole;
  renderer.render_steps(steps, view_of(scene), [&](Frame& frame) { whole.push_back(frame.eyes[0]); });
  EXPECT_EQ(frames_done, 3);
  std::jthread canceller([&] { renderer.cancel(); });
  canceller.join();
  EXPECT_THROW(renderer.render_steps(steps, view_of(scene), [](Frame&) {}), Cancelled);
  EXPECT_TRUE(bit_identical(renderer.render(view_of(scene)).eyes[0], whole.back()));
}

TEST_F(RendererTest, StereoEyesAreOrderedEachFromItsOwnEye) {
  Scene scene = scene_for_tests();
  scene.stereo.mode = StereoMode::separate;
  scene.stereo.eye_separation = 0.4;
  const Volume volume = make_volume(scene);
  Renderer many(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 5));
  Renderer one(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 1));
  const Frame a = many.render(view_of(scene)), b = one.render(view_of(scene));
  ASSERT_EQ(a.eyes.size(), 2u);
  for (int eye = 0; eye < 2; ++eye) EXPECT_LT(image_difference(a.eyes[eye], b.eyes[eye]).max_abs, 1e-6) << eye;
  EXPECT_FALSE(bit_identical(a.eyes[0], a.eyes[1]));
}

TEST_F(RendererTest, AnotherClippingEqualsARendererMadeForIt) {
  Scene scene = scene_for_tests();
  scene.render.clip.planes = {{{1.0, 0.2, 0.0}, 0.3}};
  const Volume volume = make_volume(scene);
  Renderer changed(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 2));
  const Image first = changed.render(view_of(scene)).eyes[0];
  // Another clipping needs bricks the first cut away: they are uploaded, the others stay.
  scene.render.clip.planes = {{{-0.3, 1.0, 0.1}, -0.2}};
  scene.render.clip.crop = CropBox{{-0.9, -1.0, -0.5}, {0.7, 1.0, 1.0}};
  Renderer made(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 2));
  const Image second = changed.render(view_of(scene)).eyes[0];
  EXPECT_TRUE(bit_identical(second, made.render(view_of(scene)).eyes[0]));
  EXPECT_FALSE(bit_identical(first, second));
  // A renderer made without clipping holds every brick, and renders any clipping as well.
  Scene plain = scene_for_tests();
  Renderer unclipped(testing::test_instance(), volume, scene.transfer_function, options_for(plain, 2));
  EXPECT_LE(testing::compare(unclipped.render(view_of(scene)).eyes[0], second).max_abs, 1e-6);
}

// A plane keeping x >= 0.3, then one keeping x <= -0.3, in 16 bricks: the second shows bricks the
// first cut away, which upload once; going back uploads nothing.
TEST_F(RendererTest, AnotherClippingUploadsOnlyTheBricksItShows) {
  Scene scene = scene_for_tests();
  scene.render.clip.planes = {{{1.0, 0.0, 0.0}, 0.3}};
  const Volume volume = make_volume(scene);
  RendererOptions options = options_for(scene, 2);
  options.bricks_per_device = 8;
  Renderer changed(testing::test_instance(), volume, scene.transfer_function, options);
  const Frame first = changed.render(view_of(scene));
  const int uploads = changed.devices().uploads();
  std::vector<bool> held;
  for (int id = 0; id < 16; ++id) held.push_back(!changed.devices().brick_empty(id));

  Scene other = scene;
  other.render.clip.planes = {{{-1.0, 0.0, 0.0}, 0.3}};
  RendererOptions other_options = options;
  other_options.settings = other.render;
  Renderer made(testing::test_instance(), volume, other.transfer_function, other_options);
  const Frame second = changed.render(view_of(other));
  EXPECT_TRUE(bit_identical(second.eyes[0], made.render(view_of(other)).eyes[0]));
  int shown = 0, newly_shown = 0;
  for (int id = 0; id < 16; ++id) {
    shown += !changed.devices().brick_empty(id);
    newly_shown += !changed.devices().brick_empty(id) && !held[std::size_t(id)];
  }
  ASSERT_GT(newly_shown, 0) << "the second plane must show bricks the first cut away";
  EXPECT_EQ(made.devices().uploads(), shown);
  EXPECT_EQ(changed.devices().uploads(), uploads + newly_shown);

  const Frame back = changed.render(view_of(scene));
  EXPECT_TRUE(bit_identical(back.eyes[0], first.eyes[0]));
  EXPECT_EQ(back.stats.uploaded_bytes, 0u);
  EXPECT_EQ(changed.devices().uploads(), uploads + newly_shown);
}

TEST_F(RendererTest, AcrossRanksWithClippingEqualsOneProcess) {
  Scene scene = scene_for_tests();
  scene.render.clip.planes = {{{1.0, 0.2, 0.0}, 0.1}, {{0.1, 0.3, -1.0}, -0.4}};
  const Volume volume = make_volume(scene);
  Renderer alone(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 4));
  const Image expected = alone.render(view_of(scene)).eyes[0];
  InProcessHub hub(4);
  std::vector<Image> images(4);
  std::vector<std::jthread> ranks;
  for (int r = 0; r < 4; ++r)
    ranks.emplace_back([&, r] {
      RendererOptions options = options_for(scene, 1);
      options.communicator = &hub.rank(r);
      options.strategy = {StrategyKind::binary_swap, 4};
      Renderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
      images[std::size_t(r)] = renderer.render(view_of(scene)).eyes[0];
    });
  ranks.clear();
  EXPECT_TRUE(bit_identical(images[0], expected));
}

TEST_F(RendererTest, AcrossRanksEqualsOneProcess) {
  const Scene scene = scene_for_tests();
  const Volume volume = make_volume(scene);
  Renderer alone(testing::test_instance(), volume, scene.transfer_function, options_for(scene, 3));
  const Image expected = alone.render(view_of(scene)).eyes[0];
  for (StrategyKind kind : {StrategyKind::direct, StrategyKind::binary_swap, StrategyKind::tree}) {
    InProcessHub hub(3);
    std::vector<Image> images(3);
    std::vector<std::jthread> ranks;
    for (int r = 0; r < 3; ++r)
      ranks.emplace_back([&, r] {
        RendererOptions options = options_for(scene, 1);
        options.communicator = &hub.rank(r);
        options.strategy = {kind, 4};
        Renderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
        images[std::size_t(r)] = renderer.render(view_of(scene)).eyes[0];
      });
    ranks.clear();
    EXPECT_TRUE(bit_identical(images[0], expected)) << to_string(kind);
  }
}

}  // namespace
}  // namespace strata
