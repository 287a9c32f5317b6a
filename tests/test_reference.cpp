// The CPU reference renderer: exact on the analytic box, converging on Marschner-Lobb, and its
// trilinear interpolation.
#include <atomic>

#include <gtest/gtest.h>

#include <strata/reference/reference_renderer.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/core/errors.hpp>
#include <strata/core/image_difference.hpp>
#include "test_scenes.hpp"

namespace strata {
namespace {

using testing::chord_length;
using testing::compare;

double worst_box_error(const Scene& scene, const Volume& volume) {
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  Image image = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
  glm::dvec4 tf = scene.transfer_function.evaluate(0.5);
  return testing::max_abs_error(image, [&](int x, int y) {
    Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
    double alpha = -std::expm1(-tf.w * chord_length(ray.origin, ray.direction, volume.box_lo(), volume.box_hi()));
    return glm::dvec4(glm::dvec3(tf) * alpha, alpha);
  });
}

TEST(ReferenceRenderer, ConstantBoxMatchesTheClosedFormForAnyStep) {
  Scene scene = testing::constant_box_scene({0.9, 0.6, 0.3}, 1.3);
  scene.camera.eye = {2.7, -3.1, 1.9};
  Volume volume = make_volume(scene);
  for (double step : {0.01, 0.07, 0.5, 1.3, 5.0}) {
    scene.render.step = step;
    // Float output: the bound is float rounding of the stored pixel.
    EXPECT_LT(worst_box_error(scene, volume), 1e-6) << "step " << step;
  }
  scene.camera.eye = {0.3, -0.2, 0.1};  // inside the box
  scene.camera.fov_y_deg = 100.0;
  EXPECT_LT(worst_box_error(scene, volume), 1e-6);
}

TEST(ReferenceRenderer, ConvergesAsTheStepShrinks) {
  Scene scene = testing::marschner_lobb_scene(32, 40);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  double voxel = scene.spacing.x;
  auto render_at = [&](double step) {
    RenderSettings settings = scene.render;
    settings.step = step;
    return render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, settings);
  };
  Image finest = render_at(voxel / 32);
  double coarse = compare(render_at(voxel / 2), finest).max_abs;
  double converged = compare(render_at(voxel / 8), finest).max_abs;
  // The midpoint rule's error falls as step^2 on smooth data; the kinks of trilinear filtering and of
  // the transfer function slow that a little. Measured: about 2e-2 at voxel / 2 and 1.6e-3 at voxel / 8.
  EXPECT_LT(converged, coarse / 8.0);
  EXPECT_LT(converged, 5e-3);
  EXPECT_EQ(converged_settings(volume, scene.render).step, voxel / 8);
}

TEST(ReferenceRenderer, TrilinearHitsVoxelCentresAndClampsAtTheEdge) {
  Scene scene = testing::marschner_lobb_scene(8, 8);
  scene.volume.type = VoxelType::float32;
  Volume volume = make_volume(scene);
  glm::dvec3 lo = volume.box_lo();
  auto centre = [&](int i, int j, int k) { return lo + (glm::dvec3(i, j, k) + 0.5) * volume.spacing; };
  EXPECT_DOUBLE_EQ(sample_trilinear(volume, centre(3, 4, 5)), volume.normalized(3, 4, 5));
  double mid = 0.5 * (volume.normalized(3, 4, 5) + volume.normalized(4, 4, 5));
  EXPECT_NEAR(sample_trilinear(volume, 0.5 * (centre(3, 4, 5) + centre(4, 4, 5))), mid, 1e-15);
  // Between the box face and the outermost voxel centre the value is that voxel's (clamp to edge).
  EXPECT_DOUBLE_EQ(sample_trilinear(volume, glm::dvec3(lo.x, centre(0, 2, 2).y, centre(0, 2, 2).z)),
                   volume.normalized(0, 2, 2));
}

TEST(ReferenceRenderer, ReportsEveryRowAndStopsWhenCancelled) {
  Scene scene = default_scene();
  scene.width = 24;
  scene.height = 20;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  int last = 0, calls = 0;
  WorkControl control;
  control.progress = [&](const ProgressEvent& event) {
    EXPECT_EQ(event.total, scene.height);
    EXPECT_EQ(event.done, last + 1);  // one call at a time, in order
    last = event.done;
    ++calls;
  };
  const Image whole = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                       scene.render, nullptr, control);
  EXPECT_EQ(calls, scene.height);

  // Cancelled from the progress callback (another thread in an application) after a few rows.
  std::atomic<bool> cancel = false;
  control.cancel = &cancel;
  control.progress = [&](const ProgressEvent& event) {
    if (event.done == 3) cancel = true;
  };
  EXPECT_THROW(render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render,
                                nullptr, control),
               Cancelled);
  // The next render, not cancelled, is the same image.
  cancel = false;
  control.progress = nullptr;
  const Image again = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                       scene.render, nullptr, control);
  EXPECT_TRUE(bit_identical(whole, again));
}

}  // namespace
}  // namespace strata
