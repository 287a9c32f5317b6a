// Camera rays and the ray-box intersection (shaders/rays.h and engine/camera.cpp).
#include <cmath>

#include <gtest/gtest.h>

#include <strata/core/camera.hpp>
#include <strata/shaders/rays.h>

namespace strata {
namespace {

const glm::dvec3 kLo(-1.0), kHi(1.0);

bool hit(glm::dvec3 o, glm::dvec3 d, double& t0, double& t1) { return shared::intersect_box(o, d, kLo, kHi, t0, t1); }

TEST(RayBox, AxisAlignedRaysWithExactZeroComponents) {
  double t0, t1;
  ASSERT_TRUE(hit({0, -5, 0}, {0, 1, 0}, t0, t1));
  EXPECT_DOUBLE_EQ(t0, 4.0);
  EXPECT_DOUBLE_EQ(t1, 6.0);
  // The origin lies exactly on the x = -1 slab plane with d.x = 0: no NaN from 0 * inf.
  ASSERT_TRUE(hit({-1, -5, 0.5}, {0, 1, 0}, t0, t1));
  EXPECT_DOUBLE_EQ(t1 - t0, 2.0);
  EXPECT_FALSE(hit({1.5, -5, 0}, {0, 1, 0}, t0, t1));
  // In float too, as the shader runs it.
  float f0, f1;
  ASSERT_TRUE(shared::intersect_box(glm::vec3(-1, 0.25f, -4), glm::vec3(0, 0, 1), glm::vec3(-1), glm::vec3(1), f0, f1));
  EXPECT_FLOAT_EQ(f0, 3.0f);
  EXPECT_FLOAT_EQ(f1, 5.0f);
}

TEST(RayBox, GrazingRays) {
  double t0, t1;
  // Touching an edge at a single point: no length inside, a miss.
  EXPECT_FALSE(hit({2, 0, 0}, glm::normalize(glm::dvec3(-1, 1, 0)), t0, t1));
  // Running exactly in a face plane: the box is closed, so the ray is inside along the whole face,
  // with finite bounds (no NaN from the zero components).
  ASSERT_TRUE(hit({-3, 0.25, 1}, {1, 0, 0}, t0, t1));
  EXPECT_DOUBLE_EQ(t0, 2.0);
  EXPECT_DOUBLE_EQ(t1, 4.0);
  // Just outside the face plane: a miss.
  EXPECT_FALSE(hit({-3, 0.25, std::nextafter(1.0, 2.0)}, {1, 0, 0}, t0, t1));
  // Entering a face at a shallow slant still has length.
  EXPECT_TRUE(hit({-3, 0, 0.99}, glm::normalize(glm::dvec3(1, 0, 0.001)), t0, t1));
  EXPECT_GT(t1, t0);
}

TEST(RayBox, EyeInsideStartsAtZero) {
  double t0, t1;
  ASSERT_TRUE(hit({0.5, 0, 0}, {1, 0, 0}, t0, t1));
  EXPECT_EQ(t0, 0.0);
  EXPECT_DOUBLE_EQ(t1, 0.5);
  ASSERT_TRUE(hit({0.2, -0.3, 0.1}, glm::normalize(glm::dvec3(-1, 2, 0.5)), t0, t1));
  EXPECT_EQ(t0, 0.0);
}

TEST(RayBox, BehindTheOriginIsAMiss) {
  double t0, t1;
  EXPECT_FALSE(hit({0, 5, 0}, {0, 1, 0}, t0, t1));
}

TEST(CameraRays, RightIsForwardCrossUpAndRowZeroIsTop) {
  Camera camera;
  camera.eye = {0, -5, 0};
  camera.target = {0, 0, 0};
  camera.up = {0, 0, 1};
  camera.fov_y_deg = 90.0;
  CameraRays rays = camera_rays(camera, 4, 2);
  Ray top_left = pixel_ray(rays, 0, 0, 4, 2);
  Ray bottom_right = pixel_ray(rays, 3, 1, 4, 2);
  EXPECT_LT(top_left.direction.x, 0.0);  // looking along +y with up +z, +x is to the right
  EXPECT_GT(top_left.direction.z, 0.0);
  EXPECT_GT(bottom_right.direction.x, 0.0);
  EXPECT_LT(bottom_right.direction.z, 0.0);
  EXPECT_NEAR(glm::length(top_left.direction), 1.0, 1e-15);
  // The pixel centre (x + 0.5) / w: with fov 90 and aspect 2, the top-left pixel points at
  // (-2 * 0.75, 1, 0.5) before normalization.
  glm::dvec3 expected = glm::normalize(glm::dvec3(-1.5, 1.0, 0.5));
  EXPECT_NEAR(glm::distance(top_left.direction, expected), 0.0, 1e-15);
}

TEST(CameraRays, OrthographicRaysAreParallelAndSpanTheHeight) {
  Camera camera;
  camera.projection = Projection::orthographic;
  camera.eye = {0, 0, 10};
  camera.target = {0, 0, 0};
  camera.up = {0, 1, 0};
  camera.ortho_height = 4.0;
  CameraRays rays = camera_rays(camera, 8, 8);
  Ray a = pixel_ray(rays, 0, 0, 8, 8);
  Ray b = pixel_ray(rays, 7, 7, 8, 8);
  EXPECT_EQ(a.direction, glm::dvec3(0, 0, -1));
  EXPECT_EQ(b.direction.x, 0.0);  // exactly zero components
  EXPECT_NEAR(b.origin.y - a.origin.y, -4.0 * 7.0 / 8.0, 1e-12);
}

TEST(CameraRays, RejectsDegenerateCameras) {
  Camera camera;
  camera.eye = camera.target = {1, 1, 1};
  EXPECT_THROW(camera_rays(camera, 4, 4), std::invalid_argument);
  camera.eye = {0, 0, 5};
  camera.target = {0, 0, 0};
  camera.up = {0, 0, 1};
  EXPECT_THROW(camera_rays(camera, 4, 4), std::invalid_argument);
}

}  // namespace
}  // namespace strata
