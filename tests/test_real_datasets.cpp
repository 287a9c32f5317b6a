// The three real datasets of scripts/fetch-data, loaded and rendered on lavapipe with validation on
// (RealData.*, which ctest runs after the fetch_real_data fixture).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>

#include <gtest/gtest.h>

#include <strata/core/camera.hpp>
#include <strata/core/image.hpp>
#include <strata/core/scene.hpp>
#include <strata/io/volume_file.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- the real datasets

// Where scripts/fetch-data put the datasets (ctest's fetch_real_data fixture runs it first).
fs::path source_dir() { return STRATA_SOURCE_DIR; }

struct Footprint {
  double covered = 0.0;  // fraction of pixels with alpha > 0.05
  double max_alpha = 0.0;
  bool finite = true;
};

Footprint footprint(const Image& image) {
  Footprint f;
  std::size_t covered = 0;
  for (const glm::vec4& p : image.pixels) {
    f.finite = f.finite && std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a);
    covered += p.a > 0.05f;
    f.max_alpha = std::max(f.max_alpha, double(p.a));
  }
  f.covered = double(covered) / double(image.pixels.size());
  return f;
}

// The scene as shipped, at a size lavapipe renders quickly with validation on.
Image render_small(const Scene& scene, const Volume& volume) {
  Scene small = scene;
  small.width = 128;
  small.height = 128 * scene.height / scene.width;
  CameraRays rays = camera_rays(small.camera, small.width, small.height);
  RayCaster caster(testing::test_device(), volume, small.transfer_function);
  return caster.render(rays, small.width, small.height, small.render);
}

template <class T>
std::pair<double, double> min_max(const Volume& v) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < v.voxel_count(); ++i) {
    T x;
    std::memcpy(&x, v.voxels().data() + i * sizeof(T), sizeof(T));
    lo = std::min(lo, double(x)), hi = std::max(hi, double(x));
  }
  return {lo, hi};
}

using RealData = testing::VulkanTest;

TEST_F(RealData, CtHeadInHounsfieldUnits) {
  Scene scene = load_scene_file(source_dir() / "scenes/ct-head.json");
  Volume volume = make_volume(scene);
  EXPECT_EQ(volume.dims, glm::ivec3(256, 256, 108));
  EXPECT_EQ(volume.type, VoxelType::int16);
  EXPECT_NEAR(volume.spacing.x, 0.957, 1e-3);
  EXPECT_EQ(volume.spacing.z, 1.5);
  EXPECT_EQ(volume.file_info->value_range, glm::dvec2(-1024, 3033));
  auto [lo, hi] = min_max<std::int16_t>(volume);
  EXPECT_EQ(lo, -1024);     // air
  EXPECT_GT(hi, 2000);      // dense bone and teeth
  Footprint f = footprint(render_small(scene, volume));
  EXPECT_TRUE(f.finite);
  EXPECT_GT(f.covered, 0.25) << "the head should fill a good part of the frame";
  EXPECT_LT(f.covered, 0.9) << "with air around it";
  EXPECT_GT(f.max_alpha, 0.95) << "bone is opaque";
}

TEST_F(RealData, Colin27MriBrain) {
  Scene scene = load_scene_file(source_dir() / "scenes/mri-brain.json");
  Volume volume = make_volume(scene);
  EXPECT_EQ(volume.dims, glm::ivec3(301, 370, 316));
  EXPECT_EQ(volume.type, VoxelType::uint8);
  EXPECT_EQ(volume.file_info->format, FileFormat::nifti);
  EXPECT_EQ(volume.file_info->data.encoding, Encoding::gzip);
  auto [lo, hi] = min_max<std::uint8_t>(volume);
  EXPECT_EQ(lo, 0);
  EXPECT_GT(hi, 100);
  Footprint f = footprint(render_small(scene, volume));
  EXPECT_TRUE(f.finite);
  EXPECT_GT(f.covered, 0.25);
  EXPECT_LT(f.covered, 0.9);
  EXPECT_GT(f.max_alpha, 0.95);
}

TEST_F(RealData, OceanTemperatureOneTimeStepWithLandEmpty) {
  Scene scene = load_scene_file(source_dir() / "scenes/ocean-temperature.json");
  Volume volume = make_volume(scene);
  EXPECT_EQ(volume.dims, glm::ivec3(180, 90, 19));
  EXPECT_EQ(volume.file_info->time_steps, 12);
  EXPECT_EQ(volume.file_info->variable, "TEMP");
  EXPECT_EQ(volume.file_info->flipped, glm::bvec3(false, false, true));  // depth is positive down
  EXPECT_EQ(volume.file_info->data.byte_order, ByteOrder::big);        // a classic file, raw at an offset
  // Records interleave TEMP's slab with the TIME coordinate's 8 bytes.
  EXPECT_EQ(volume.file_info->time_step_bytes, 180u * 90 * 19 * 4 + 8);
  EXPECT_EQ(volume.value_range, glm::dvec2(-2, 30));
  ASSERT_EQ(volume.warnings.size(), 2u);  // uneven depths, and the scene's spacing over the file's
  std::size_t land = 0;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < volume.voxel_count(); ++i) {
    double v = volume.normalized(i);
    if (v < -0.5) {
      ++land;
      continue;
    }
    lo = std::min(lo, v * 32 - 2), hi = std::max(hi, v * 32 - 2);
  }
  EXPECT_GT(land, volume.voxel_count() / 4) << "land and sea floor are fill values";
  EXPECT_GE(lo, -3.0);  // sea water, in degrees Celsius (the atlas dips to -3)
  EXPECT_LT(hi, 35.0);
  EXPECT_GT(hi, 25.0);  // the tropics
  Footprint f = footprint(render_small(scene, volume));
  EXPECT_TRUE(f.finite);
  EXPECT_GT(f.covered, 0.2);
  EXPECT_LT(f.covered, 0.9);
}

}  // namespace
}  // namespace strata
