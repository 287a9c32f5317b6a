// The viewer's host-side parts: exact sRGB encoding for display, nearest scaling and byte order, and
// the orbit controller's camera moves. The window and swapchain are tested end to end under Xvfb
// (viewer_tests.sh).
#include <cmath>

#include <gtest/gtest.h>

#include "image_files.hpp"
#include "viewer/display_pixels.hpp"
#include "viewer/orbit_controller.hpp"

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

TEST(OrbitController, StartsAtTheSceneCameraExactly) {
  const OrbitController controller(test_camera());
  EXPECT_EQ(controller.camera().eye, test_camera().eye);
  EXPECT_EQ(controller.camera().target, test_camera().target);
}

TEST(OrbitController, OrbitKeepsTheDistanceAndStopsShortOfThePole) {
  OrbitController controller(test_camera());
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

TEST(OrbitController, ZoomAndPan) {
  OrbitController controller(test_camera());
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

}  // namespace
}  // namespace strata::viewer
