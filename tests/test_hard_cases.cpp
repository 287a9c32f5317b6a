// Hard numerical cases of the issue "Speed against error", each against an expected value or a
// derived bound. Thin fog, the plain high-extinction box and eyes inside the volume are in
// test_optics.cpp, test_analytic_box.cpp and test_multi_device.cpp; NaN and Inf voxels are rejected
// at load (test_volume.cpp RawVolume.RejectsNanAndInfVoxels, test_volume_files.cpp
// BadInput.NanAndInfVoxelsUnlessTheyAreTheFillValue, docs/formats.md).
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include <glm/gtc/packing.hpp>
#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/shaders/optics.h>
#include <strata/reference/reference_renderer.hpp>
#include <strata/core/render_error.hpp>
#include "test_scenes.hpp"
#include <strata/partition/visibility_order.hpp>
#include <strata/core/volume_generators.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::compare;

// A float32 volume with value fn(i, j, k) at voxel (i, j, k), values mapped as given ([0, 1]).
Volume float_volume(glm::ivec3 dims, glm::dvec3 spacing, const std::function<float(int, int, int)>& fn) {
  Volume v;
  v.dims = dims;
  v.spacing = spacing;
  v.type = VoxelType::float32;
  v.data.resize(v.voxel_count() * sizeof(float));
  auto* out = reinterpret_cast<float*>(v.data.data());
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) *out++ = fn(i, j, k);
  return v;
}

Image gpu_image(const Volume& volume, const Scene& scene, FrameTimings* timings = nullptr) {
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  return caster.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height, scene.render,
                       timings);
}

Image reference_image(const Volume& volume, const Scene& scene) {
  return render_reference(volume, scene.transfer_function, camera_rays(scene.camera, scene.width, scene.height),
                          scene.width, scene.height, scene.render);
}

bool all_finite(const Image& image) { return non_finite_pixels(image).count == 0; }

// An orthographic camera looking along +y from y = -4: every ray enters the [-1, 1] box at t = 3, so
// a step dividing 3 puts a lattice point on the entry face.
Camera along_y(double height) {
  Camera camera;
  camera.projection = Projection::orthographic;
  camera.eye = {0.0, -4.0, 0.0};
  camera.ortho_height = height;
  return camera;
}

using HardCases = testing::VulkanTest;

// sigma d = 1e3 in the first segment: exp(-1e3) is 0 in float, the weight T_before - T_after is
// exactly 1, the colour the emission itself, and termination stops every ray after that sample.
TEST_F(HardCases, ExtinctionOfAThousandPerStepSaturatesInTheFirstSample) {
  const glm::dvec3 colour(0.4, 0.5, 0.6);
  Scene scene = testing::constant_box_scene(colour, 8000.0);
  scene.camera = along_y(1.5);
  scene.width = scene.height = 16;
  scene.render.step = 0.25;  // first segment [3, 3.125]: sigma d = 1e3
  scene.render.ert_transmittance = 1e-3;
  Volume volume = make_volume(scene);
  FrameTimings timings;
  Image image = gpu_image(volume, scene, &timings);
  EXPECT_EQ(timings.samples, 16u * 16u) << "one sample per ray";
  for (const glm::vec4& p : image.pixels) {
    ASSERT_TRUE(all_finite(image));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], colour[c], 1e-6);
    EXPECT_EQ(p.a, 1.0f);
  }
}

TEST(HardCasesCpu, ThousandsOfSaturatedStepsStayFiniteWithoutTermination) {
  glm::vec3 radiance(0.0f), radiance_error(0.0f);
  float depth = 0.0f, error = 0.0f, transmittance = 1.0f;
  for (int i = 0; i < 10000; ++i)
    shared::accumulate_segment(radiance, radiance_error, depth, error, transmittance, glm::vec3(0.3f, 0.6f, 0.9f),
                               1e4f, 0.1f);
  EXPECT_TRUE(std::isfinite(depth) && std::isfinite(error));
  EXPECT_EQ(transmittance, 0.0f);
  EXPECT_NEAR(radiance.b, 0.9f, 1e-7f);
  EXPECT_EQ(shared::step_alpha(depth), 1.0f);
}

// The trilinear filter against the continuous Marschner-Lobb signal, away from the clamped border:
// the error falls with resolution (toward h^2 once the 6-cycle signal is resolved).
TEST(HardCasesCpu, TrilinearErrorOnMarschnerLobbFallsWithResolution) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> inside(-0.9, 0.9);
  std::vector<glm::dvec3> points(20000);
  for (glm::dvec3& p : points) p = {inside(rng), inside(rng), inside(rng)};
  std::vector<double> rmse;
  for (int n : {32, 64, 128, 256}) {
    VolumeSource source;
    source.generator = Generator::marschner_lobb;
    source.dims = glm::ivec3(n);
    source.type = VoxelType::float32;
    Volume volume = generate_volume(source, glm::dvec3(2.0 / n));
    double sum = 0.0;
    for (glm::dvec3 p : points) sum += std::pow(sample_trilinear(volume, p) - marschner_lobb(p.x, p.y, p.z), 2);
    rmse.push_back(std::sqrt(sum / double(points.size())));
    std::printf("ML %d^3: trilinear RMSE %.3g\n", n, rmse.back());
  }
  for (std::size_t i = 1; i < rmse.size(); ++i) EXPECT_LT(rmse[i], 0.6 * rmse[i - 1]) << i;
  EXPECT_LT(rmse.back(), 0.3 * rmse[rmse.size() - 2]) << "second order once resolved";
}

// A 1^3 volume is a constant box (closed form); 2^3 and 1 x N x N are checked against the reference
// on the same lattice, from an oblique eye and along the thin axis.
TEST_F(HardCases, OneVoxelVolumeMatchesTheClosedForm) {
  Scene scene = testing::constant_box_scene({0.7, 0.2, 0.9}, 1.5, 1);
  scene.camera.eye = {2.7, -3.1, 1.9};
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  Image image = gpu_image(volume, scene);
  ASSERT_TRUE(all_finite(image));
  double worst = testing::max_abs_error(image, [&](int x, int y) {
    Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
    double alpha = -std::expm1(-1.5 * testing::chord_length(ray.origin, ray.direction, volume.box_lo(), volume.box_hi()));
    return glm::dvec4(glm::dvec3(0.7, 0.2, 0.9) * alpha, alpha);
  });
  EXPECT_LE(worst, 1e-4);
}

void expect_tiny_volume_matches_reference(glm::ivec3 dims) {
  Volume volume = float_volume(dims, glm::dvec3(2.0) / glm::dvec3(dims),
                               [](int i, int j, int k) { return float(0.2 + 0.3 * i + 0.17 * j + 0.05 * k); });
  Scene scene = testing::marschner_lobb_scene(2, 32);
  scene.render.step = 0.05;
  for (glm::dvec3 eye : {glm::dvec3(2.7, -3.1, 1.9), glm::dvec3(-4.0, 0.1, 0.05)}) {
    scene.camera.eye = eye;
    Image gpu = gpu_image(volume, scene);
    ASSERT_TRUE(all_finite(gpu));
    EXPECT_LT(compare(gpu, reference_image(volume, scene)).max_abs, 2e-4) << dims.x << "x" << dims.y << "x" << dims.z;
  }
}

TEST_F(HardCases, TwoCubedVolumeMatchesTheReference) { expect_tiny_volume_matches_reference({2, 2, 2}); }
TEST_F(HardCases, OneByNByNVolumeMatchesTheReference) { expect_tiny_volume_matches_reference({1, 24, 24}); }

// Spacing 1 : 2 : 4 along x, y, z: the box is still exact (closed form), and Marschner-Lobb on such a
// grid matches the reference on the same lattice.
TEST_F(HardCases, AnisotropicSpacing) {
  Scene box = testing::constant_box_scene({0.9, 0.6, 0.3}, 1.3);
  box.volume.dims = {16, 8, 4};
  box.spacing = {0.125, 0.25, 0.5};
  box.camera.eye = {2.7, -3.1, 1.9};
  box.render.step = 0.07;
  Volume volume = make_volume(box);
  EXPECT_EQ(volume.box_hi(), glm::dvec3(1.0));
  CameraRays rays = camera_rays(box.camera, box.width, box.height);
  Image image = gpu_image(volume, box);
  DifferenceSum worst;
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x) {
      Ray ray = pixel_ray(rays, x, y, box.width, box.height);
      double alpha = -std::expm1(-1.3 * testing::chord_length(ray.origin, ray.direction, volume.box_lo(), volume.box_hi()));
      worst.add(double(image.at(x, y).a), alpha);
    }
  EXPECT_LE(worst.max_abs(), 1e-4);

  Scene ml = testing::marschner_lobb_scene(32, 48);
  ml.volume.dims = {48, 24, 12};
  ml.spacing = {2.0 / 48, 2.0 / 24, 2.0 / 12};  // 1 : 2 : 4, over [-1, 1]^3
  ml.render.step = 0.5 * ml.spacing.x;
  Volume anisotropic = make_volume(ml);
  EXPECT_LT(compare(gpu_image(anisotropic, ml), reference_image(anisotropic, ml)).max_abs, 2e-4);
}

// The same Marschner-Lobb content as uint8, uint16 and float32: the GPU images differ from one another
// by what quantization changes in the reference images, plus the same-lattice tolerance of each.
TEST_F(HardCases, EightSixteenBitAndFloatDataRenderTheSameWithinQuantization) {
  Scene scene = testing::marschner_lobb_scene(32, 48);
  std::vector<Image> gpu, reference;
  for (VoxelType type : {VoxelType::uint8, VoxelType::uint16, VoxelType::float32}) {
    scene.volume.type = type;
    Volume volume = make_volume(scene);
    gpu.push_back(gpu_image(volume, scene));
    reference.push_back(reference_image(volume, scene));
  }
  for (int t : {0, 1}) {
    double quantization = compare(reference[t], reference[2]).max_abs;
    double measured = compare(gpu[t], gpu[2]).max_abs;
    std::printf("type %d against float: GPU %.3g, reference %.3g\n", t, measured, quantization);
    EXPECT_LE(measured, quantization + 2 * 2e-4) << t;
  }
  EXPECT_LT(compare(gpu[1], gpu[2]).max_abs, 5e-4) << "16 bits quantize below the float noise";
}

// Orthographic rays exactly in the root split plane of two bricks (the middle column of an odd-width
// image): each sample on the shared face must be taken by exactly one brick.
TEST_F(HardCases, RaysInsideABrickFaceCompositeToTheSingleDeviceImage) {
  Scene scene = testing::marschner_lobb_scene(32, 33);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {2, 1, {}});
  const KdNode& root = renderer.partition().nodes()[std::size_t(renderer.partition().root())];
  ASSERT_EQ(root.axis, 0) << "a cube is split along x first";
  double plane = volume.box_lo().x + root.split * volume.spacing.x;
  scene.camera.projection = Projection::orthographic;
  scene.camera.eye = {plane, 0.0, 4.0};
  scene.camera.target = {plane, 0.0, 0.0};
  scene.camera.up = {0, 1, 0};
  scene.camera.ortho_height = 2.4;
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  ASSERT_EQ(pixel_ray(rays, 16, 10, 33, 33).origin.x, plane);
  MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
  std::vector<const PartialImage*> ordered;
  for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
    ordered.push_back(&frame.partials[std::size_t(brick)]);
  Image bricks = composite_front_to_back(ordered, scene.width, scene.height);
  Image single = gpu_image(volume, scene), reference = reference_image(volume, scene);
  double column_alpha = 0.0;
  DifferenceSum worst;
  for (int y = 0; y < scene.height; ++y) {
    column_alpha = std::max(column_alpha, double(single.at(16, y).a));
    for (int c = 0; c < 4; ++c) worst.add(double(bricks.at(16, y)[c]), double(reference.at(16, y)[c]));
  }
  EXPECT_GT(column_alpha, 0.05) << "the in-plane column must see the volume";
  EXPECT_LT(worst.max_abs(), 2e-4);
  EXPECT_LE(compare(bricks, single).max_abs, 1e-5);
}

// Termination at T_ert changes no channel by more than T_ert * max(1, max colour) (docs/optics.md),
// plus the float rounding of the two alphas (a few ulps of 1): the alpha difference is the
// transmittance left at the stop, which sits just below T_ert.
TEST_F(HardCases, EarlyTerminationStaysWithinItsBound) {
  Scene scene = testing::marschner_lobb_scene(48, 64);
  Volume volume = make_volume(scene);
  scene.render.ert_transmittance = 0.0;
  Image full = gpu_image(volume, scene);
  for (double ert : {1e-3, 1e-2, 1e-1}) {
    scene.render.ert_transmittance = ert;
    FrameTimings timings;
    double difference = compare(gpu_image(volume, scene, &timings), full).max_abs;
    double bound = ert_error_bound(scene.transfer_function, ert);
    std::printf("ERT %g: max abs %.9g, bound %.9g, %llu samples\n", ert, difference, bound,
                (unsigned long long)timings.samples);
    EXPECT_GT(difference, 0.0) << "termination must have stopped rays early";
    EXPECT_LE(difference, bound + 4 * std::ldexp(1.0, -24)) << ert;
  }
}

// A box whose value ramps linearly along y (float voxels), seen along y: the colour ramps with it and
// sigma is constant, so the exact image is a closed form, and the lattice's midpoint rule has an h^2
// error there. The Richardson estimate from a half-step tile must be within 2x of the true error.
class StepErrorOnARamp : public testing::VulkanTest {
 protected:
  static constexpr double kSigma = 2.0;
  static glm::dvec3 colour(double v) { return glm::dvec3(v, 1.0 - v, 0.5); }

  // integral over [s0, s1] of (a + b s) sigma exp(-sigma s) ds.
  static double linear_times_exponential(double a, double b, double s0, double s1) {
    double e0 = std::exp(-kSigma * s0), e1 = std::exp(-kSigma * s1);
    return (a + b * s0) * e0 - (a + b * s1) * e1 + b / kSigma * (e0 - e1);
  }

  // The voxel centres are at s = (j + 1/2) / 8 along the 2-unit chord with v = s / 2 there; clamp to
  // edge holds v at 1/32 and 31/32 in the outer half voxels.
  static glm::dvec4 exact_pixel() {
    glm::dvec4 out(0.0, 0.0, 0.0, -std::expm1(-2.0 * kSigma));
    for (int c = 0; c < 3; ++c) {
      double base = colour(0.0)[c], slope = colour(1.0)[c] - base;  // per unit of v
      out[c] = linear_times_exponential(base + slope / 32, 0.0, 0.0, 1.0 / 16) +
               linear_times_exponential(base, slope / 2, 1.0 / 16, 31.0 / 16) +
               linear_times_exponential(base + slope * 31 / 32, 0.0, 31.0 / 16, 2.0);
    }
    return out;
  }
};

TEST_F(StepErrorOnARamp, RichardsonEstimateWithinTwiceTheTrueError) {
  Volume volume = float_volume({4, 16, 4}, {0.5, 0.125, 0.5}, [](int, int j, int) { return float((j + 0.5) / 16); });
  TransferFunction tf({{0.0, colour(0.0), kSigma}, {1.0, colour(1.0), kSigma}});
  Camera camera = along_y(1.0);
  const int size = 16;
  CameraRays rays = camera_rays(camera, size, size);
  RayCaster caster(testing::test_device(), volume, tf);
  glm::dvec4 exact = exact_pixel();
  for (double step : {0.125, 0.0625}) {
    RenderSettings settings;
    settings.step = step;
    settings.ert_transmittance = 0.0;
    Image full = caster.render(rays, size, size, settings);
    RenderSettings half = settings;
    half.step = step / 2;
    Rect tile = centred_tile(size, size, 8);
    StepErrorEstimate estimate = estimate_step_error(full, caster.render_partial(0, rays, size, size, tile, half));
    double sum = 0.0;
    for (int y = tile.y; y < tile.y + tile.height; ++y)
      for (int x = tile.x; x < tile.x + tile.width; ++x)
        for (int c = 0; c < 4; ++c) sum += std::pow(full.at(x, y)[c] - exact[c], 2);
    double truth = std::sqrt(sum / (4.0 * double(tile.area())));
    std::printf("step %g: true RMSE %.3g, estimated %.3g\n", step, truth, estimate.rmse);
    EXPECT_GT(truth, 1e-5) << "the step error must stand above float noise";
    EXPECT_GT(estimate.rmse, 0.5 * truth);
    EXPECT_LT(estimate.rmse, 2.0 * truth);
  }
}

// RGBA16F partials (test only; partials are RGBA32F): rounding each stored value to half changes it
// by at most eps = 2^-11 relative (2^-25 absolute below half's smallest normal, 2^-14). Over
// front-to-back compositing out = sum_k T_k c_k, the first-order change is
//   sum_k T_k dc_k - sum_j da_j T_j B_j     (B_j: the colour composited behind layer j, <= m A_j)
// so |d out| <= eps (out + m A), m = max(1, largest emission), A the pixel's alpha: independent of
// the layer count K, unlike the naive K eps. K 2^-25 per value for subnormals and K 2^-23 for the two
// composites' own float rounding come on top.
TEST_F(HardCases, HalfFloatPartialsStayWithinTheDerivedBound) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {4, 2, {}});
  MultiDeviceFrame frame = renderer.render(camera_rays(scene.camera, scene.width, scene.height), scene.width,
                                           scene.height, scene.render);
  std::vector<PartialImage> halves = frame.partials;
  for (PartialImage& p : halves)
    for (glm::vec4& v : p.pixels)
      for (int c = 0; c < 4; ++c) v[c] = glm::unpackHalf1x16(glm::packHalf1x16(v[c]));
  std::vector<const PartialImage*> full_order, half_order;
  for (int brick : visibility_order(renderer.partition(), volume, scene.camera)) {
    full_order.push_back(&frame.partials[std::size_t(brick)]);
    half_order.push_back(&halves[std::size_t(brick)]);
  }
  Image full = composite_front_to_back(full_order, scene.width, scene.height);
  Image half = composite_front_to_back(half_order, scene.width, scene.height);
  const double eps = std::ldexp(1.0, -11), m = std::max(1.0, max_emission(scene.transfer_function));
  const double k = double(full_order.size());
  double worst = 0.0, worst_ratio = 0.0;
  for (std::size_t i = 0; i < full.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      double error = std::abs(double(half.pixels[i][c]) - full.pixels[i][c]);
      double bound = eps * (full.pixels[i][c] + m * full.pixels[i].a) + k * (std::ldexp(1.0, -25) + std::ldexp(1.0, -23));
      worst = std::max(worst, error);
      worst_ratio = std::max(worst_ratio, error / bound);
      ASSERT_LE(error, bound) << "pixel " << i << " channel " << c;
    }
  std::printf("RGBA16F partials, K = %g: max abs %.3g (naive K eps %.3g), worst error / bound %.2f\n", k, worst,
              k * eps, worst_ratio);
  EXPECT_GT(worst, 0.0);
}

}  // namespace
}  // namespace strata
