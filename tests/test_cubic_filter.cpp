// The tricubic B-spline filter (render.filter "cubic"): its error against the continuous
// Marschner-Lobb signal beside trilinear's, the GPU's eight-fetch form against the reference's 64-tap
// sum, bricks (two ghost layers) against one device, and skipping still lossless with it.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/reference/reference_renderer.hpp>
#include "test_scenes.hpp"
#include <strata/partition/visibility_order.hpp>
#include <strata/core/volume_generators.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::compare;

// Cubic B-spline interpolation coefficients along one line (Unser's recursive filter, pole
// sqrt(3) - 2, mirror boundaries): the B-spline of these passes through the samples.
void prefilter_line(std::vector<double>& c) {
  const double z = std::sqrt(3.0) - 2.0;
  std::size_t n = c.size();
  for (double& v : c) v *= (1.0 - z) * (1.0 - 1.0 / z);
  double sum = c[0], zk = z;
  for (std::size_t k = 1; k < std::min<std::size_t>(n, 40); ++k, zk *= z) sum += zk * c[k];
  c[0] = sum;
  for (std::size_t k = 1; k < n; ++k) c[k] += z * c[k - 1];
  c[n - 1] = z / (z * z - 1.0) * (c[n - 1] + z * c[n - 2]);
  for (std::size_t k = n - 1; k-- > 0;) c[k] = z * (c[k + 1] - c[k]);
}

Volume prefiltered(const Volume& samples) {
  glm::ivec3 n = samples.dims;
  std::vector<double> v(samples.voxel_count());
  const float* in = reinterpret_cast<const float*>(samples.voxels().data());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = in[i];
  glm::ivec3 stride(1, n.x, n.x * n.y);
  for (int axis = 0; axis < 3; ++axis) {
    int a = (axis + 1) % 3, b = (axis + 2) % 3;
    std::vector<double> line(std::size_t(n[axis]));
    for (int j = 0; j < n[b]; ++j)
      for (int i = 0; i < n[a]; ++i) {
        std::size_t base = std::size_t(i) * stride[a] + std::size_t(j) * stride[b];
        for (int k = 0; k < n[axis]; ++k) line[std::size_t(k)] = v[base + std::size_t(k) * stride[axis]];
        prefilter_line(line);
        for (int k = 0; k < n[axis]; ++k) v[base + std::size_t(k) * stride[axis]] = line[std::size_t(k)];
      }
  }
  Volume out = samples;
  out.value_range = {0.0, 1.0};
  float* dst = reinterpret_cast<float*>(out.data.data());
  for (std::size_t i = 0; i < v.size(); ++i) dst[i] = float(v[i]);
  return out;
}

// The B-spline on the raw voxels (what render.filter "cubic" does) smooths: it does not pass through
// the samples, so against the signal it is first a low-pass filter, with an h^2 error larger than
// trilinear's. On prefiltered coefficients (cubic interpolation) the error falls as h^4.
TEST(CubicFilterCpu, ErrorOnMarschnerLobbAgainstTrilinear) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inside(-0.9, 0.9);
  std::vector<glm::dvec3> points(20000);
  for (glm::dvec3& p : points) p = {inside(rng), inside(rng), inside(rng)};
  std::vector<double> interpolating;
  for (int n : {32, 64, 128}) {
    VolumeSource source;
    source.generator = Generator::marschner_lobb;
    source.dims = glm::ivec3(n);
    source.type = VoxelType::float32;
    Volume volume = generate_volume(source, glm::dvec3(2.0 / n));
    Volume coefficients = prefiltered(volume);
    double linear = 0.0, smoothing = 0.0, cubic = 0.0;
    for (glm::dvec3 p : points) {
      double truth = marschner_lobb(p.x, p.y, p.z);
      linear += std::pow(sample_trilinear(volume, p) - truth, 2);
      smoothing += std::pow(sample_tricubic(volume, p) - truth, 2);
      cubic += std::pow(sample_tricubic(coefficients, p) - truth, 2);
    }
    double count = double(points.size());
    std::printf("ML %d^3 RMSE: trilinear %.3g, B-spline on voxels %.3g, B-spline on prefiltered %.3g\n", n,
                std::sqrt(linear / count), std::sqrt(smoothing / count), std::sqrt(cubic / count));
    EXPECT_GT(smoothing, linear) << "the B-spline smooths";
    interpolating.push_back(std::sqrt(cubic / count));
    if (n >= 64) {
      EXPECT_LT(cubic, 0.5 * linear);
    }
  }
  EXPECT_LT(interpolating[2], 0.15 * interpolating[1]) << "fourth order once resolved";
}

using CubicFilter = testing::VulkanTest;

Scene cubic_scene(int dims, int size) {
  Scene scene = testing::marschner_lobb_scene(dims, size);
  scene.render.filter = Filter::cubic;
  return scene;
}

TEST_F(CubicFilter, GpuMatchesTheReferenceOnTheSameLattice) {
  Scene scene = cubic_scene(64, 96);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  Image gpu = caster.render(rays, scene.width, scene.height, scene.render);
  Image same = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
  RenderSettings linear = scene.render;
  linear.filter = Filter::linear;
  testing::ImageDifference d = compare(gpu, same);
  double versus_linear = compare(gpu, caster.render(rays, scene.width, scene.height, linear)).max_abs;
  std::printf("cubic GPU vs reference: max %.3g rmse %.3g; cubic vs linear: max %.3g\n", d.max_abs, d.rmse,
              versus_linear);
  EXPECT_LT(d.max_abs, 2e-4);  // measured 3.5e-5, as trilinear: the fetches filter in float
  EXPECT_LT(d.rmse, 1e-5);     // measured 1.0e-6
  EXPECT_GT(versus_linear, 1e-2);
}

TEST_F(CubicFilter, BricksEqualOneDeviceAndSkippingStaysBitIdentical) {
  Scene scene = cubic_scene(40, 48);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  Image single = caster.render(rays, scene.width, scene.height, scene.render);
  RenderSettings no_skipping = scene.render;
  no_skipping.skipping = false;
  Image unskipped = caster.render(rays, scene.width, scene.height, no_skipping);
  EXPECT_TRUE(bit_identical(single, unskipped));
  MultiDeviceOptions options{4, 1, {}};
  options.reach = sample_reach(scene.render, volume.spacing);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
  std::vector<const PartialImage*> ordered;
  for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
    ordered.push_back(&frame.partials[std::size_t(brick)]);
  double error = compare(composite_front_to_back(ordered, scene.width, scene.height), single).max_abs;
  std::printf("cubic, 4 bricks vs one device: max %.3g\n", error);
  EXPECT_LE(error, 1e-5);
}

// Regression: the gradient of the cubic field reads two voxels past a sample's cell, one more than
// the two ghost layers held, and bricks differed from one device by 4.6e-3.
TEST_F(CubicFilter, ShadedBricksEqualOneDevice) {
  Scene scene = cubic_scene(24, 40);
  scene.render.ert_transmittance = 0.0;
  scene.render.shading = true;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  Image single = caster.render(rays, scene.width, scene.height, scene.render);
  MultiDeviceOptions options{4, 1, {}};
  options.reach = sample_reach(scene.render, volume.spacing);
  EXPECT_EQ(options.reach.ghosts, 3);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
  MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
  std::vector<const PartialImage*> ordered;
  for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
    ordered.push_back(&frame.partials[std::size_t(brick)]);
  EXPECT_LE(compare(composite_front_to_back(ordered, scene.width, scene.height), single).max_abs, 1e-5);
}

}  // namespace
}  // namespace strata
