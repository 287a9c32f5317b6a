// The pre-integrated transfer function: the closed-form table against numerical integration, the
// spike case (a narrow peak that point sampling misses at large steps), the GPU against the reference
// with the same model, and skipping still lossless with pre-integration on.
#include <chrono>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include <strata/composite/composite.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/core/preintegration.hpp>
#include <strata/partition/visibility_order.hpp>
#include <strata/reference/reference_renderer.hpp>
#include "test_scenes.hpp"
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using testing::compare;

// A narrow peak of extinction at v = 0.5, 0.01 wide at its base, in one colour: an isosurface-like
// layer. Colour constant across it, so what pre-integration neglects (attenuation inside a
// segment) only moves the colour weighting, not the opacity.
TransferFunction spike() {
  glm::dvec3 c(1.0, 0.8, 0.5);
  return TransferFunction({{0.0, c, 0.0}, {0.495, c, 0.0}, {0.5, c, 400.0}, {0.505, c, 0.0}, {1.0, c, 0.0}});
}

TEST(Preintegration, ClosedFormMatchesFineNumericalIntegration) {
  TransferFunction tf = testing::marschner_lobb_scene(8, 8).transfer_function;
  for (auto [front, back] : {std::pair{0.1, 0.9}, {0.65, 0.31}, {0.5, 0.5000001}, {0.0, 1.0}, {0.44, 0.56}}) {
    for (const TransferFunction& f : {tf, spike()}) {
      const int n = 200000;  // midpoint rule: error about (b - a)^2 max|f''| / (24 n^2), tiny
      double h = (back - front) / n, depth = 0.0;
      glm::dvec3 weighted(0.0);
      for (int i = 0; i < n; ++i) {
        glm::dvec4 o = f.evaluate(front + (i + 0.5) * h);
        depth += o.w * h;
        weighted += glm::dvec3(o) * o.w * h;
      }
      glm::dvec4 exact = preintegrated(f, front, back);
      EXPECT_NEAR(exact.w, depth / (back - front), 1e-6 * (1.0 + exact.w)) << front << " " << back;
      if (depth != 0.0) {
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(exact[c], weighted[c] / depth, 1e-6) << front << " " << back;
      }
    }
  }
  EXPECT_EQ(preintegrated(spike(), 0.5, 0.5).w, 400.0);  // on the diagonal: the point value
  EXPECT_EQ(preintegrated(spike(), 0.2, 0.4).w, 0.0);    // exactly 0 where sigma is
  auto start = std::chrono::steady_clock::now();
  std::vector<glm::vec4> table = preintegration_table(tf);
  std::printf("%d^2 table: %.0f ms\n", kPreintegrationTableSize,
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  EXPECT_EQ(table[1], glm::vec4(preintegrated(tf, 1.0 / (kPreintegrationTableSize - 1), 0.0)));
}

using PreintegrationGpu = testing::VulkanTest;

Scene spike_scene() {
  Scene scene = testing::marschner_lobb_scene(64, 64);
  scene.transfer_function = spike();
  scene.render.ert_transmittance = 0.0;
  return scene;
}

// A field smooth at the scale of the steps tested: v = 1 - |p| / sqrt(3) over [-1, 1]^3 (float32),
// so the spike is a spherical shell of radius 0.87, an isosurface. Pre-integration assumes the value
// linear along each segment; on Marschner-Lobb at 64^3 (a period of 11 voxels) that fails at steps of
// a few voxels, and so does the gain (see docs/optics.md).
Volume shell_volume(int n) {
  Volume volume;
  volume.dims = glm::ivec3(n);
  volume.spacing = glm::dvec3(2.0 / n);
  volume.type = VoxelType::float32;
  volume.data.resize(std::size_t(n) * n * n * sizeof(float));
  float* v = reinterpret_cast<float*>(volume.data.data());
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) * volume.spacing - 1.0;
        *v++ = float(1.0 - glm::length(p) / std::sqrt(3.0));
      }
  return volume;
}

struct SpikeErrors {
  double point = 0.0, preintegrated = 0.0;
};

// The GPU's RMSE against a converged point-sampled reference (step voxel/32: the peak is 0.01 wide,
// about 0.55 voxel of the shell's field, 9 reference steps).
TEST_F(PreintegrationGpu, SpikeErrorAtLargeStepsFallsTenfold) {
  Scene scene = spike_scene();
  Volume volume = shell_volume(64);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  double voxel = volume.spacing.x;
  RenderSettings converged = scene.render;
  converged.step = voxel / 32.0;
  Image truth = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, converged);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  for (double steps : {0.5, 1.0, 2.0, 4.0}) {
    RenderSettings settings = scene.render;
    settings.step = steps * voxel;
    SpikeErrors e;
    e.point = compare(caster.render(rays, scene.width, scene.height, settings), truth).rmse;
    settings.preintegration = true;
    e.preintegrated = compare(caster.render(rays, scene.width, scene.height, settings), truth).rmse;
    std::printf("spike, step %.2g voxel: RMSE point %.3g, pre-integrated %.3g (%.1fx)\n", steps, e.point,
                e.preintegrated, e.point / e.preintegrated);
    if (steps >= 2.0) {
      EXPECT_GE(e.point, 10.0 * e.preintegrated) << "step " << steps << " voxels";
    }
  }
}

TEST_F(PreintegrationGpu, GpuMatchesTheReferenceWithTheSameModel) {
  Scene scene = spike_scene();
  scene.render.preintegration = true;
  scene.render.step = 2.0 * 2.0 / 64;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  for (bool shading : {false, true}) {
    scene.render.shading = shading;
    Image gpu = caster.render(rays, scene.width, scene.height, scene.render);
    Image same = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
    testing::ImageDifference d = compare(gpu, same);
    std::printf("pre-integrated%s, GPU vs reference: max %.3g rmse %.3g\n", shading ? ", shaded" : "", d.max_abs,
                d.rmse);
    // Measured 6.7e-2 / 1.1e-3: the 1024^2 table's bilinear interpolation, worst where a segment's
    // ends both lie inside the 0.01-wide peak (the ray turns around in value there).
    EXPECT_LT(d.max_abs, 1e-1);
    EXPECT_LT(d.rmse, 2e-3);
  }
}

// A segment's ends lie within half a step of its owned lattice point; the bricks hold ghost layers
// that reach that far (sample_reach), so bricks add up to the single-device image at any step.
// Regression: with two ghost layers whatever the step, 10-voxel steps differed by 0.023 (0.24 shaded).
TEST_F(PreintegrationGpu, BricksEqualOneDeviceAtAnyStep) {
  Scene scene = testing::marschner_lobb_scene(40, 48);
  scene.render.preintegration = true;
  scene.render.ert_transmittance = 0.0;  // each brick would stop on its own opacity
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RayCaster caster(testing::test_device(), volume, scene.transfer_function);
  for (bool shading : {false, true})
    for (double steps : {0.5, 3.0, 10.0}) {
      scene.render.step = steps * volume.spacing.x;
      scene.render.shading = shading;
      MultiDeviceOptions options{3, 1, {}};
      options.reach = sample_reach(scene.render, volume.spacing);
      MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, options);
      Image single = caster.render(rays, scene.width, scene.height, scene.render);
      MultiDeviceFrame frame = renderer.render(rays, scene.width, scene.height, scene.render);
      std::vector<const PartialImage*> ordered;
      for (int brick : visibility_order(renderer.partition(), volume, scene.camera))
        ordered.push_back(&frame.partials[std::size_t(brick)]);
      double error = compare(composite_front_to_back(ordered, scene.width, scene.height), single).max_abs;
      std::printf("pre-integrated%s, step %.1f voxels, 3 bricks vs one device: max %.3g\n",
                  shading ? ", shaded" : "", steps, error);
      // Shaded, the gradient's direction amplifies the last-bit differences of texture coordinates
      // taken from another box origin where the field is nearly flat (measured up to 5.8e-5 at 10
      // voxels, and as large with more ghost layers than needed: rounding, not missing voxels).
      EXPECT_LE(error, shading ? 1e-4 : 1e-5) << steps << " voxels" << (shading ? ", shaded" : "");
    }
}

TEST_F(PreintegrationGpu, SkippingStaysBitIdentical) {
  for (Scene scene : {spike_scene(), load_scene_file(std::filesystem::path(STRATA_SOURCE_DIR) / "scenes/sparse.json")}) {
    scene.width = scene.height = 64;
    scene.render.preintegration = true;
    Volume volume = make_volume(scene);
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    RayCaster caster(testing::test_device(), volume, scene.transfer_function);
    RenderSettings off = scene.render;
    off.skipping = false;
    FrameTimings with_timings, without_timings;
    Image with = caster.render(rays, scene.width, scene.height, scene.render, &with_timings);
    Image without = caster.render(rays, scene.width, scene.height, off, &without_timings);
    EXPECT_TRUE(bit_identical(with, without));
    EXPECT_LT(with_timings.samples, without_timings.samples);
  }
}

}  // namespace
}  // namespace strata
