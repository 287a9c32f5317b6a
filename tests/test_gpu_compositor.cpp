// GpuCompositor against the CPU compositor: the same over() (shaders/compositing.h) in the same
// order, so the images should match exactly; 1e-6 is the contract.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <stdexcept>

#include <strata/composite/composite.hpp>
#include <strata/render/gpu_compositor.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

using GpuCompositorTest = testing::VulkanTest;

std::vector<PartialImage> random_partials(int count, int width, int height, std::mt19937& rng) {
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<PartialImage> partials;
  for (int k = 0; k < count; ++k) {
    int x = pick(0, width - 1), y = pick(0, height - 1);
    Rect rect{x, y, pick(1, width - x), pick(1, height - y)};
    if (k % 4 == 3) rect.width = 0;  // an empty partial: skipped
    PartialImage p{k, rect, std::vector<glm::vec4>(rect.area())};
    for (glm::vec4& v : p.pixels) {
      float a = unit(rng);
      v = {unit(rng) * a, unit(rng) * a, unit(rng) * a, a};
    }
    partials.push_back(std::move(p));
  }
  return partials;
}

// Within 1e-6 is required; bitwise equality is expected too (it holds on lavapipe).
void expect_matches_cpu(GpuCompositor& gpu, const std::vector<PartialImage>& partials, int width, int height) {
  std::vector<const PartialImage*> order;
  for (const PartialImage& p : partials) order.push_back(&p);
  order.push_back(nullptr);  // skipped, as on the CPU
  Image expected = composite_front_to_back(order, width, height);
  Image actual = gpu.composite(order, width, height);
  ASSERT_EQ(actual.width, width);
  ASSERT_EQ(actual.height, height);
  ASSERT_EQ(actual.pixels.size(), expected.pixels.size());
  float worst = 0.0f;
  std::size_t inexact = 0;
  for (std::size_t i = 0; i < expected.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      float d = std::abs(actual.pixels[i][c] - expected.pixels[i][c]);
      worst = std::max(worst, d);
      inexact += d != 0.0f;
    }
  EXPECT_LE(worst, 1e-6f) << width << "x" << height;
  EXPECT_EQ(inexact, 0u) << "components not bitwise equal (within 1e-6 is the contract)";
}

TEST_F(GpuCompositorTest, MatchesCpuOnOverlappingAndEmptyPartials) {
  vk::Device& device = testing::test_device();
  GpuCompositor gpu(device);
  std::mt19937 rng(11);
  struct Size {
    int width, height;
  };
  for (Size size : {Size{1, 1}, Size{17, 5}, Size{300, 200}})
    for (int count : {0, 1, 2, 5, 9}) {
      SCOPED_TRACE(std::to_string(count) + " partials");
      expect_matches_cpu(gpu, random_partials(count, size.width, size.height, rng), size.width, size.height);
    }
}

// Buffers grow and are reused across frames: a smaller frame after a larger one must not see the
// larger one's leftovers.
TEST_F(GpuCompositorTest, IsReusedAcrossFramesOfDifferentSizes) {
  GpuCompositor gpu(testing::test_device());
  std::mt19937 rng(12);
  struct Frame {
    int width, height, count;
  };
  for (Frame f : {Frame{300, 200, 6}, Frame{17, 5, 3}, Frame{1, 1, 1}, Frame{300, 200, 2}, Frame{640, 360, 8},
                  Frame{17, 5, 0}})
    expect_matches_cpu(gpu, random_partials(f.count, f.width, f.height, rng), f.width, f.height);
}

TEST_F(GpuCompositorTest, EmptyImageAndBadPartials) {
  GpuCompositor gpu(testing::test_device());
  EXPECT_TRUE(gpu.composite({}, 0, 7).pixels.empty());
  PartialImage short_pixels{1, Rect{0, 0, 2, 2}, std::vector<glm::vec4>(3)};
  const PartialImage* order[] = {&short_pixels};
  EXPECT_THROW(gpu.composite(order, 4, 4), std::invalid_argument);
}

TEST_F(GpuCompositorTest, SaysToUseTheCpuBeyondTheStorageBufferLimit) {
  vk::Device& device = testing::test_device();
  GpuCompositor gpu(device);
  // One pixel wider than the limit allows for the output buffer; no partial needs allocating.
  std::size_t limit_pixels = device.limits().maxStorageBufferRange / sizeof(glm::vec4);
  int width = 16384, height = int(limit_pixels / 16384 + 1);
  if (uint64_t(height) > device.limits().maxComputeWorkGroupCount[1]) GTEST_SKIP() << "limit too large to reach";
  try {
    gpu.composite({}, width, height);
    FAIL() << "no error past maxStorageBufferRange";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CPU"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace strata
