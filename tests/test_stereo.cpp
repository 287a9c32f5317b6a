// Off-axis stereo: the camera math, zero/crossed/uncrossed disparity against the formula, no vertical
// parallax, mono equality at zero separation, and a split plane between the eyes.
#include <cstdio>

#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/core/stereo.hpp>
#include <strata/io/stereo_images.hpp>
#include "test_scenes.hpp"
#include <strata/partition/visibility_order.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

Camera looking_along_y() {
  Camera camera;
  camera.eye = {0.0, -4.0, 0.0};
  camera.target = {0.0, 0.0, 0.0};
  camera.up = {0.0, 0.0, 1.0};
  camera.fov_y_deg = 30.0;
  return camera;
}

TEST(StereoCamera, BothEyesMeetOnTheConvergencePlaneAndNeverToeIn) {
  Camera camera = looking_along_y();
  StereoSettings settings;
  settings.eye_separation = 0.3;
  settings.convergence = 4.0;
  StereoPair pair = stereo_pair(camera, 64, 48, settings);
  EXPECT_DOUBLE_EQ(glm::distance(pair.left_eye, pair.right_eye), 0.3);
  EXPECT_LT(pair.left_eye.x, pair.right_eye.x);  // left is left: -x when looking along +y with up +z
  for (auto [x, y] : {std::pair{0, 0}, std::pair{63, 47}, std::pair{31, 20}}) {
    Ray l = pixel_ray(pair.left, x, y, 64, 48), r = pixel_ray(pair.right, x, y, 64, 48);
    // Both rays cross the plane y = 0 (4 units ahead) at the same point: zero parallax there.
    glm::dvec3 pl = l.origin + (-l.origin.y / l.direction.y) * l.direction;
    glm::dvec3 pr = r.origin + (-r.origin.y / r.direction.y) * r.direction;
    EXPECT_NEAR(glm::distance(pl, pr), 0.0, 1e-12);
  }
  // Parallel view axes: the image planes are the same plane, only sheared (no rotation of the eyes).
  EXPECT_EQ(pair.left.direction_du, pair.right.direction_du);
  EXPECT_EQ(pair.left.direction_dv, pair.right.direction_dv);
  EXPECT_THROW(stereo_pair(Camera{Projection::orthographic}, 8, 8, settings), std::invalid_argument);
}

TEST(StereoCamera, DefaultsFollowTheScene) {
  StereoPair pair = stereo_pair(looking_along_y(), 64, 48, StereoSettings{});
  EXPECT_DOUBLE_EQ(pair.convergence, 4.0);
  EXPECT_DOUBLE_EQ(pair.eye_separation, 4.0 / 30.0);
}

// A float volume over [-1, 1]^3, empty but for small dense balls.
Volume balls(const std::vector<glm::dvec3>& centres, double radius, int dims) {
  Volume volume;
  volume.dims = glm::ivec3(dims);
  volume.spacing = glm::dvec3(2.0 / dims);
  volume.type = VoxelType::float32;
  std::vector<float> values(volume.voxel_count(), 0.0f);
  for (int z = 0; z < dims; ++z)
    for (int y = 0; y < dims; ++y)
      for (int x = 0; x < dims; ++x) {
        glm::dvec3 p = volume.box_lo() + (glm::dvec3(x, y, z) + 0.5) * volume.spacing;
        for (glm::dvec3 c : centres)
          if (glm::distance(p, c) < radius) values[(std::size_t(z) * dims + y) * dims + x] = 1.0f;
      }
  auto bytes = std::as_bytes(std::span(values));
  volume.data.assign(bytes.begin(), bytes.end());
  return volume;
}

glm::dvec2 alpha_centroid(const Image& image) {
  glm::dvec2 sum(0.0);
  double weight = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      double a = image.at(x, y).a;
      sum += a * glm::dvec2(x + 0.5, y + 0.5);
      weight += a;
    }
  return sum / weight;
}

std::vector<Image> render_eyes(MultiDeviceRenderer& renderer, const Volume& volume, const Camera& camera,
                               const StereoSettings& settings, int width, int height, RenderSettings render) {
  StereoPair pair = stereo_pair(camera, width, height, settings);
  CameraRays eyes[] = {pair.left, pair.right};
  MultiDeviceFrame frame = renderer.render(eyes, width, height, render);
  std::vector<Image> images;
  for (int e = 0; e < 2; ++e) {
    Camera eye_camera = camera;
    eye_camera.eye = e == 0 ? pair.left_eye : pair.right_eye;
    std::vector<const PartialImage*> ordered;
    for (int brick : visibility_order(renderer.partition(), volume, eye_camera))
      ordered.push_back(e == 0 ? &frame.partials[std::size_t(brick)] : &frame.second_eye_partials[std::size_t(brick)]);
    images.push_back(composite_front_to_back(ordered, width, height));
  }
  return images;
}

TransferFunction opaque_white() {
  return TransferFunction({{0.0, glm::dvec3(1.0), 0.0}, {0.1, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 400.0}});
}

using Stereo = testing::VulkanTest;

TEST_F(Stereo, DisparityMatchesTheOffAxisFormulaWithoutVerticalParallax) {
  const int size = 256;
  Camera camera = looking_along_y();
  RenderSettings render;
  render.step = 0.005;
  render.ert_transmittance = 0.0;
  StereoSettings settings;
  settings.eye_separation = 0.25;
  settings.convergence = 4.0;
  // One ball at a time, so each eye's alpha centroid is that ball's image.
  for (double depth : {4.0, 3.5, 4.6}) {
    Volume volume = balls({{0.3, depth - 4.0, 0.2}}, 0.08, 96);
    TransferFunction tf = opaque_white();
    MultiDeviceRenderer renderer(testing::test_instance(), volume, tf, {1, 1, {}});
    std::vector<Image> eyes = render_eyes(renderer, volume, camera, settings, size, size, render);
    glm::dvec2 left = alpha_centroid(eyes[0]), right = alpha_centroid(eyes[1]);
    double expected = disparity_pixels(camera, size, size, 0.25, 4.0, depth);
    std::printf("depth %.2f: disparity %.3f px (formula %.3f), vertical %.4f px\n", depth, right.x - left.x,
                expected, right.y - left.y);
    EXPECT_NEAR(right.x - left.x, expected, 0.5) << "depth " << depth;
    EXPECT_NEAR(right.y, left.y, 0.05) << "vertical parallax at depth " << depth;
    if (depth < 4.0) {
      EXPECT_LT(right.x - left.x, -1.0) << "nearer than convergence: crossed";
    }
    if (depth > 4.0) {
      EXPECT_GT(right.x - left.x, 1.0) << "farther: uncrossed";
    }
  }
}

TEST_F(Stereo, ZeroSeparationGivesTheMonoImageExactly) {
  Scene scene = testing::marschner_lobb_scene(32, 48);
  Volume volume = make_volume(scene);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {2, 1, {}});
  StereoSettings settings;
  settings.eye_separation = 0.0;
  std::vector<Image> eyes = render_eyes(renderer, volume, scene.camera, settings, 48, 48, scene.render);
  CameraRays mono = camera_rays(scene.camera, 48, 48);
  MultiDeviceFrame frame = renderer.render(mono, 48, 48, scene.render);
  std::vector<const PartialImage*> ordered;
  for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
    ordered.push_back(&frame.partials[std::size_t(brick)]);
  Image expected = composite_front_to_back(ordered, 48, 48);
  EXPECT_EQ(eyes[0].pixels, expected.pixels);
  EXPECT_EQ(eyes[1].pixels, expected.pixels);
}

TEST_F(Stereo, ASplitPlaneBetweenTheEyesGivesEachEyeItsOwnOrder) {
  Scene scene = testing::marschner_lobb_scene(32, 48);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {2, 1, {}});
  const KdNode& root = renderer.partition().nodes()[0];
  ASSERT_EQ(root.axis, 0) << "a cube splits along x first";
  double plane = volume.box_lo().x + root.split * volume.spacing.x;
  Camera camera = looking_along_y();  // eyes at x = plane -+ 0.1: on either side of the split
  camera.eye.x = camera.target.x = plane;
  StereoSettings settings;
  settings.eye_separation = 0.2;
  StereoPair pair = stereo_pair(camera, 48, 48, settings);
  Camera left = camera, right = camera;
  left.eye = pair.left_eye;
  right.eye = pair.right_eye;
  ASSERT_NE(visibility_order(renderer.partition(), volume, left), visibility_order(renderer.partition(), volume, right));
  std::vector<Image> eyes = render_eyes(renderer, volume, camera, settings, 48, 48, scene.render);
  RayCaster single(testing::test_device(), volume, scene.transfer_function);
  EXPECT_LE(testing::compare(eyes[0], single.render(pair.left, 48, 48, scene.render)).max_abs, 1e-5);
  EXPECT_LE(testing::compare(eyes[1], single.render(pair.right, 48, 48, scene.render)).max_abs, 1e-5);
}

// Regression: the left eye exactly on the first split plane, inside the volume, on 2 to 8 devices.
// Looking along y moves the eyes along x exactly (right = (1, 0, 0)), so centring the pair half the
// separation above the plane puts the left eye on it to the bit.
TEST_F(Stereo, AnEyeOnASplitPlaneInsideTheVolumeEqualsOneDevice) {
  Scene scene = testing::marschner_lobb_scene(32, 40);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  RayCaster single(testing::test_device(), volume, scene.transfer_function);
  for (int devices = 2; devices <= 8; ++devices) {
    MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {devices, 1, {}});
    const KdNode& root = renderer.partition().nodes()[0];
    ASSERT_EQ(root.axis, 0) << "a cube splits along x first";
    Camera camera;
    camera.eye = {volume.box_lo().x + root.split * volume.spacing.x + 0.125, -0.3, 0.1};
    camera.target = camera.eye + glm::dvec3(0.0, 1.0, 0.0);
    camera.fov_y_deg = 100.0;
    StereoSettings settings;
    settings.eye_separation = 0.25;
    StereoPair pair = stereo_pair(camera, 40, 40, settings);
    ASSERT_EQ(pair.left_eye.x, volume.box_lo().x + root.split * volume.spacing.x);
    std::vector<Image> eyes = render_eyes(renderer, volume, camera, settings, 40, 40, scene.render);
    EXPECT_LE(testing::compare(eyes[0], single.render(pair.left, 40, 40, scene.render)).max_abs, 1e-5) << devices;
    EXPECT_LE(testing::compare(eyes[1], single.render(pair.right, 40, 40, scene.render)).max_abs, 1e-5) << devices;
  }
}

TEST(StereoImages, LayoutsPutEachEyeWhereItBelongs) {
  Image left(3, 2), right(3, 2);
  left.at(1, 1) = glm::vec4(1, 0, 0, 1);
  right.at(1, 1) = glm::vec4(0, 0, 1, 1);
  Image sbs = side_by_side(left, right);
  EXPECT_EQ(sbs.width, 6);
  EXPECT_EQ(sbs.at(1, 1), left.at(1, 1));
  EXPECT_EQ(sbs.at(4, 1), right.at(1, 1));
  Image tb = top_bottom(left, right);
  EXPECT_EQ(tb.height, 4);
  EXPECT_EQ(tb.at(1, 3), right.at(1, 1));
  // Anaglyph: the left eye's red reaches the red channel, the right eye's blue the blue channel.
  Image ana = anaglyph_dubois(left, right);
  EXPECT_GT(ana.at(1, 1).r, 0.4f);
  EXPECT_GT(ana.at(1, 1).b, 1.0f - 1e-6f);
  EXPECT_FLOAT_EQ(ana.at(0, 0).a, 0.0f);
}

TEST(StereoImages, MultiviewExrRoundTripsBothEyes) {
  Image left(4, 3), right(4, 3);
  for (std::size_t i = 0; i < left.pixels.size(); ++i) {
    left.pixels[i] = glm::vec4(float(i), 0.5f, 0.25f, 1.0f);
    right.pixels[i] = glm::vec4(0.0f, float(i), 0.75f, 0.5f);
  }
  auto path = std::filesystem::temp_directory_path() / "strata_multiview_test.exr";
  write_multiview_exr(left, right, path);
  auto [l, r] = read_multiview_exr(path);
  EXPECT_EQ(l.pixels, left.pixels);
  EXPECT_EQ(r.pixels, right.pixels);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace strata
