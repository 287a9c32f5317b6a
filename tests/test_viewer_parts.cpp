// The viewer's host-side parts: exact sRGB encoding for display, nearest scaling and byte order, the
// orbit controller's camera moves and their limits, the step limit the keys stop at, the size rule of
// the presenter and the title. The window and swapchain are tested end to end under Xvfb
// (viewer_tests.sh).
#include <cmath>

#include <gtest/gtest.h>

#include <strata/io/image_files.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include "viewer/cut_plane.hpp"
#include "viewer/display_pixels.hpp"
#include "viewer/frame_timer.hpp"
#include "viewer/orbit_controller.hpp"
#include "viewer/presenter.hpp"

namespace strata::viewer {
namespace {

TEST(SrgbEncoder, RoundsExactlyAsWritePng) {
  const SrgbEncoder encoder;
  for (int i = 0; i <= 200000; ++i) {
    const double v = i / 200000.0;
    ASSERT_EQ(encoder.encode(v), std::lround(srgb_encode(v) * 255.0)) << "linear " << v;
  }
  EXPECT_EQ(encoder.encode(-1.0), 0);
  EXPECT_EQ(encoder.encode(2.0), 255);
  EXPECT_EQ(encoder.encode(std::nan("")), 0);
}

TEST(DisplayPixels, ScalesByNearestNeighbourInSwapchainOrder) {
  Image image(2, 1);
  image.at(0, 0) = {1.0f, 0.0f, 0.0f, 1.0f};  // red, opaque
  image.at(1, 0) = {0.0f, 0.0f, 0.0f, 0.0f};  // transparent: the background shows
  std::vector<std::byte> bgra(4 * 2 * 4);
  encode_for_display(image, glm::dvec4(0.0, 0.0, 1.0, 1.0), vk::PixelOrder::bgra, 4, 2, bgra.data());
  auto px = [&](int x, int y, int c) { return int(bgra[std::size_t((y * 4 + x) * 4 + c)]); };
  for (int y = 0; y < 2; ++y) {
    EXPECT_EQ(px(1, y, 2), 255) << "red lands in byte 2 of BGRA";
    EXPECT_EQ(px(1, y, 0), 0);
    EXPECT_EQ(px(2, y, 0), 255) << "blue background in byte 0";
    EXPECT_EQ(px(3, y, 3), 255) << "opaque over an opaque background";
  }
  const Image back = decode_display_pixels(bgra.data(), vk::PixelOrder::bgra, 4, 2);
  EXPECT_FLOAT_EQ(back.at(0, 1).r, 1.0f);
  EXPECT_FLOAT_EQ(back.at(3, 0).b, 1.0f);
}

Camera test_camera() {
  Camera camera;
  camera.eye = {2.0, -3.0, 1.0};
  camera.target = {0.5, 0.0, 0.0};
  return camera;
}

Volume test_volume() {  // a 2-unit box: dims and spacing are all the controller and the limit need
  Volume volume;
  volume.dims = {64, 64, 64};
  volume.spacing = glm::dvec3(2.0 / 64.0);
  return volume;
}

OrbitController controller_for(const Camera& camera) {
  const Volume volume = test_volume();
  return OrbitController(camera, volume.box_lo(), volume.box_hi());
}

// The camera can be rendered, and some step the renderer accepts is at most the volume's diagonal
// (the largest the ] key reaches), so that the step keys never have to end the viewer.
void expect_renderable(const Camera& camera, const char* after) {
  const Volume volume = test_volume();
  CameraRays rays;
  ASSERT_NO_THROW(rays = camera_rays(camera, 96, 64)) << after;
  EXPECT_NE(camera.eye, camera.target) << after;
  EXPECT_LT(smallest_step(volume, rays), glm::length(volume.extent())) << after;
}

TEST(OrbitController, StartsAtTheSceneCameraExactly) {
  const OrbitController controller = controller_for(test_camera());
  EXPECT_EQ(controller.camera().eye, test_camera().eye);
  EXPECT_EQ(controller.camera().target, test_camera().target);
}

TEST(OrbitController, OrbitKeepsTheDistanceAndStopsShortOfThePole) {
  OrbitController controller = controller_for(test_camera());
  const double distance = glm::length(test_camera().eye - test_camera().target);
  controller.orbit({360.0, 0.0});  // 90 degrees round
  EXPECT_NEAR(glm::length(controller.camera().eye - controller.camera().target), distance, 1e-12);
  EXPECT_GT(glm::length(controller.camera().eye - test_camera().eye), 0.5 * distance);
  EXPECT_NEAR(controller.camera().eye.z, test_camera().eye.z, 1e-12) << "azimuth turns about up (z)";
  controller.orbit({0.0, 100000.0});
  const glm::dvec3 view = glm::normalize(controller.camera().target - controller.camera().eye);
  EXPECT_LT(std::abs(view.z), std::cos(0.9 * 3.14159265358979 / 180.0)) << "89 degrees at most";
  EXPECT_NO_THROW(camera_rays(controller.camera(), 64, 64));
}

TEST(OrbitController, OrbitToEitherPoleAndRoundAndRoundStaysValid) {
  OrbitController controller = controller_for(test_camera());
  for (double y : {1e9, -1e9, 1e300}) {
    controller.orbit({1e15, y});
    expect_renderable(controller.camera(), "an orbit to a pole");
    const glm::dvec3 view = glm::normalize(controller.camera().target - controller.camera().eye);
    EXPECT_LT(std::abs(view.z), std::cos(0.9 * 3.14159265358979 / 180.0)) << "up never along the view";
  }
  const double distance = glm::length(test_camera().eye - test_camera().target);
  EXPECT_NEAR(glm::length(controller.camera().eye - controller.camera().target), distance, 1e-12);
}

TEST(OrbitController, ZoomingInNeverPutsTheEyeOnTheTarget) {
  OrbitController controller = controller_for(test_camera());
  for (int i = 0; i < 20000; ++i) controller.zoom(1.0);  // 0.9^20000 underflows to 0
  expect_renderable(controller.camera(), "20000 wheel steps in");
  controller.zoom(1e300);
  expect_renderable(controller.camera(), "one huge wheel turn in");
  EXPECT_GT(glm::length(controller.camera().eye - controller.camera().target), 1e-3 * std::sqrt(12.0) * 0.999);
}

TEST(OrbitController, ZoomingOutStaysWhereSomeStepSeesTheVolume) {
  OrbitController controller = controller_for(test_camera());
  for (int i = 0; i < 20000; ++i) controller.zoom(-1.0);  // 0.9^-20000 overflows to infinity
  expect_renderable(controller.camera(), "20000 wheel steps out");
  controller.zoom(-1e300);
  expect_renderable(controller.camera(), "one huge wheel turn out");
}

TEST(OrbitController, PanningStaysNearTheVolume) {
  OrbitController controller = controller_for(test_camera());
  for (int i = 0; i < 1000; ++i) controller.pan({1e12, -1e12}, 64);
  expect_renderable(controller.camera(), "a pan of 1e15 pixels");
  const glm::dvec3 target = controller.camera().target;
  EXPECT_LE(glm::length(target), 3.0 * std::sqrt(12.0)) << "within a diagonal of the box";
  controller.zoom(-1e300);
  controller.pan({-1e300, 1e300}, 1);
  expect_renderable(controller.camera(), "zoomed out and panned to the end");
}

TEST(OrbitController, StartsOutsideItsLimitsWithoutJumping) {
  Camera far = test_camera();
  far.eye = {0.0, -1e5, 0.0};  // beyond a thousand diagonals: the limits take the start camera in
  far.target = {1e4, 0.0, 0.0};
  const OrbitController controller = controller_for(far);
  EXPECT_EQ(controller.camera().eye, far.eye);
  OrbitController moved = controller;
  moved.zoom(0.0);
  moved.pan({0.0, 0.0}, 64);
  EXPECT_NEAR(glm::length(moved.camera().eye - far.eye), 0.0, 1e-6);
  EXPECT_EQ(moved.camera().target, far.target);
}

TEST(OrbitController, OrthographicZoomKeepsAPositiveHeight) {
  Camera camera = test_camera();
  camera.projection = Projection::orthographic;
  OrbitController controller = controller_for(camera);
  for (int i = 0; i < 20000; ++i) controller.zoom(1.0);
  EXPECT_GT(controller.camera().ortho_height, 0.0);
  expect_renderable(controller.camera(), "an orthographic zoom in");
  for (int i = 0; i < 40000; ++i) controller.zoom(-1.0);
  EXPECT_LT(controller.camera().ortho_height, 1e4);
  expect_renderable(controller.camera(), "an orthographic zoom out");
  controller.pan({1e300, 1e300}, 64);
  expect_renderable(controller.camera(), "an orthographic pan");
}

TEST(OrbitController, ZoomAndPan) {
  OrbitController controller = controller_for(test_camera());
  const double distance = glm::length(test_camera().eye - test_camera().target);
  controller.zoom(1.0);
  EXPECT_NEAR(glm::length(controller.camera().eye - controller.camera().target), 0.9 * distance, 1e-12);
  const Camera before = controller.camera();
  controller.pan({10.0, 0.0}, 100);
  const glm::dvec3 moved = controller.camera().target - before.target;
  EXPECT_NEAR(glm::length(controller.camera().eye - before.eye - moved), 0.0, 1e-12) << "eye moves with target";
  const glm::dvec3 right = glm::normalize(glm::cross(before.target - before.eye, before.up));
  const double expected = 10.0 * 2.0 * 0.9 * distance * std::tan(35.0 * 3.14159265358979 / 360.0) / 100.0;
  EXPECT_NEAR(glm::dot(moved, right), -expected, 1e-9) << "a right drag moves the scene right";
}

// smallest_step is the rule make_ray_cast_params enforces: the step keys clamp to it, so it must be
// accepted itself, and anything below it refused, whichever of the two limits sets it.
TEST(SmallestStep, IsTheLimitTheRayCasterEnforces) {
  const Volume volume = test_volume();
  Camera near = test_camera(), far = test_camera(), ortho = test_camera();
  far.eye = {0.0, -5e4, 0.0};  // the 2^24 lattice limit
  ortho.projection = Projection::orthographic;
  ortho.ortho_height = 3e4;  // the rays' origins spread far across the image plane
  for (const Camera& camera : {near, far, ortho}) {
    const CameraRays rays = camera_rays(camera, 96, 64);
    const double smallest = smallest_step(volume, rays);
    RenderSettings settings;
    settings.step = smallest;
    const Rect all{0, 0, 96, 64};
    EXPECT_NO_THROW(make_ray_cast_params(volume, whole_volume_region(volume), rays, 96, 64, all, settings));
    settings.step = smallest * (1.0 - 1e-12);
    EXPECT_THROW(make_ray_cast_params(volume, whole_volume_region(volume), rays, 96, 64, all, settings), InputError);
  }
  const double sample_limit = glm::length(volume.extent()) / (STRATA_MAX_SAMPLES_PER_RAY - 2.0);
  EXPECT_DOUBLE_EQ(smallest_step(volume, camera_rays(near, 96, 64)), sample_limit) << "near: the sample limit";
  EXPECT_GT(smallest_step(volume, camera_rays(far, 96, 64)), sample_limit) << "far: the lattice limit";
}

TEST(SizeChange, RebuildsOnAnyDifferenceAndDrawsNothingWhenMinimized) {
  EXPECT_EQ(size_change({96, 96}, {96, 96}), SizeChange::none);
  EXPECT_EQ(size_change({50, 30}, {96, 96}), SizeChange::resized);
  EXPECT_EQ(size_change({128, 128}, {96, 96}), SizeChange::resized);
  EXPECT_EQ(size_change({96, 97}, {96, 96}), SizeChange::resized);
  EXPECT_EQ(size_change({0, 0}, {96, 96}), SizeChange::minimized);
  EXPECT_EQ(size_change({0, 96}, {96, 96}), SizeChange::minimized);
  EXPECT_EQ(size_change({96, 0}, {96, 96}), SizeChange::minimized);
}

TEST(WindowTitle, SaysTheSizeAndWhenAStepKeyIsAtItsLimit) {
  TitleInfo info;
  info.width = 50;
  info.height = 30;
  info.frame_ms = 10.0;
  info.stereo = "mono";
  info.transfer_function = "scene";
  info.step = 1.0 / 4096.0;
  info.step_limit = "smallest for this view";
  EXPECT_EQ(window_title(info),
            "strata view: 50x30, 10.0 ms (100.0 fps), mono, step 0.0002441 (smallest for this view), tf scene");
  info.step_limit.clear();
  EXPECT_EQ(window_title(info), "strata view: 50x30, 10.0 ms (100.0 fps), mono, step 0.0002441, tf scene");
  info.keyframes = 2;  // recorded with K
  EXPECT_EQ(window_title(info),
            "strata view: 50x30, 10.0 ms (100.0 fps), mono, step 0.0002441, tf scene, keyframes 2");
}

}  // namespace
}  // namespace strata::viewer

namespace strata::viewer {
namespace {

TEST(CutPlane, FacesTheCameraThroughTheTargetAndMovesAlongItsNormal) {
  Camera camera;
  camera.eye = {0.0, -4.0, 3.0};
  camera.target = {0.5, 0.0, 0.0};
  Clipping clip;
  clip.planes = {{{1.0, 0.0, 0.0}, -0.3}};  // the scene's own plane stays
  CutPlane cut;
  ASSERT_TRUE(cut.toggle(camera, clip));
  ASSERT_EQ(clip.planes.size(), 2u);
  const glm::dvec3 normal = glm::normalize(camera.target - camera.eye);
  EXPECT_NEAR(glm::length(clip.planes[1].normal - normal), 0.0, 1e-15);
  EXPECT_NEAR(clip.planes[1].offset, glm::dot(normal, camera.target), 1e-15);
  // Kept: what lies beyond the target; cut: the eye's side.
  EXPECT_GE(glm::dot(clip.planes[1].normal, camera.target + normal) - clip.planes[1].offset, 0.0);
  EXPECT_LT(glm::dot(clip.planes[1].normal, camera.eye) - clip.planes[1].offset, 0.0);
  cut.push(0.25, clip);
  EXPECT_NEAR(clip.planes[1].offset, glm::dot(normal, camera.target) + 0.25, 1e-15);
  EXPECT_EQ(cut.describe(), "cut +0.25");
  ASSERT_TRUE(cut.toggle(camera, clip));
  EXPECT_EQ(clip.planes.size(), 1u);
  EXPECT_EQ(cut.describe(), "");
  cut.push(1.0, clip);  // off: nothing moves
  EXPECT_EQ(clip.planes[0].offset, -0.3);

  clip.planes.assign(kMaxClipPlanes, ClipPlane{});
  EXPECT_FALSE(cut.toggle(camera, clip)) << "no room for a seventh plane";
  EXPECT_EQ(int(clip.planes.size()), kMaxClipPlanes);
}

}  // namespace
}  // namespace strata::viewer
