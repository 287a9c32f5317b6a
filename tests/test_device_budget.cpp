// --device-memory is counted, not only planned: every allocation goes through the device's ledger
// (vk/device_memory.hpp), and with a budget just large enough for the planned layout the volume
// slots' peak stays within it, on one device and two, static and time-varying. The ledger must also
// see the real allocations (a peak of at least the volume's bytes), or the first check proves nothing.
#include <gtest/gtest.h>

#include <string>

#include <strata/core/errors.hpp>
#include <strata/io/volume_sequence.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/render/renderer.hpp>
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

struct BudgetCase {
  int devices = 1;
  int steps = 1;  // 1: a static volume
};

class DeviceBudget : public ::testing::TestWithParam<BudgetCase> {};

MultiDeviceOptions layout(const BudgetCase& c) {
  MultiDeviceOptions options;
  options.devices = c.devices;
  options.residency = Residency::async;  // a static volume is cached whatever is asked
  options.prefetch = 2;
  return options;
}

// Renders every step under `options` and returns the devices' counts after the last frame.
std::vector<vk::MemoryCounts> render_all(const Scene& scene, const VolumeSequence& sequence,
                                         MultiDeviceOptions options, ResidencyPlan* plan = nullptr) {
  MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, options);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  std::vector<int> steps;
  for (int t = 0; t < sequence.steps(); ++t) steps.push_back(t);
  renderer.render_steps(steps, std::span(&rays, 1), scene.width, scene.height, scene.render);
  if (plan) *plan = renderer.residency();
  return renderer.device_memory();
}

TEST_P(DeviceBudget, VolumePeakNeverExceedsATightBudget) {
  const BudgetCase c = GetParam();
  Scene scene = testing::blobs_scene(c.steps, {24, 20, 16});
  scene.width = scene.height = 16;
  VolumeSequence sequence(scene);
  ResidencyPlan unbounded;
  render_all(scene, sequence, layout(c), &unbounded);
  // Tight: a static volume's one step exactly; a time-varying one's ring shrunk from 3 slots to 2.
  MultiDeviceOptions options = layout(c);
  const int slots = c.steps == 1 ? 1 : 2;
  options.device_memory = unbounded.step_bytes * std::uint64_t(slots);
  ResidencyPlan plan;
  const std::vector<vk::MemoryCounts> counts = render_all(scene, sequence, options, &plan);
  EXPECT_EQ(plan.slots, slots);
  ASSERT_EQ(counts.size(), std::size_t(c.devices));
  std::uint64_t most = 0;
  for (std::size_t d = 0; d < counts.size(); ++d) {
    EXPECT_LE(counts[d].volume.peak, *options.device_memory) << "device " << d;
    EXPECT_GT(counts[d].total.peak, counts[d].volume.peak) << "device " << d << ": tables and outputs count too";
    most = std::max(most, counts[d].volume.peak);
  }
  // The ledger sees the slots: the fullest device holds its planned share in every slot.
  EXPECT_GE(most, unbounded.step_bytes * std::uint64_t(slots));
}

INSTANTIATE_TEST_SUITE_P(Layouts, DeviceBudget,
                         ::testing::Values(BudgetCase{1, 1}, BudgetCase{2, 1}, BudgetCase{1, 3}, BudgetCase{2, 3}),
                         [](const auto& info) {
                           return std::to_string(info.param.devices) + "Devices" +
                                  (info.param.steps == 1 ? "Static" : "TimeVarying");
                         });

// In-core on one device, a static volume's slot holds every voxel: 2 bytes each (8-bit data is
// widened for exact filtering, brick_texels.hpp). A ledger that missed the slots would fail here.
TEST(DeviceBudgetLedger, SeesTheWholeVolumeOfAnInCoreRender) {
  Scene scene = testing::blobs_scene(1, {24, 20, 16});
  scene.width = scene.height = 16;
  VolumeSequence sequence(scene);
  const std::vector<vk::MemoryCounts> counts = render_all(scene, sequence, layout({1, 1}));
  ASSERT_EQ(counts.size(), 1u);
  EXPECT_GE(counts[0].volume.peak, std::uint64_t(24 * 20 * 16) * 2);
  EXPECT_GE(counts[0].volume.allocations, 1u);
}

// Freed memory leaves the count: a renderer made and destroyed on a borrowed device returns it to
// where it started, while the peak remembers it.
TEST(DeviceBudgetLedger, FreedMemoryLeavesTheCount) {
  vk::Device device(testing::test_instance(), 0);
  const vk::MemoryCounts before = device.memory_counts();
  Scene scene = testing::blobs_scene(1, {24, 20, 16});
  scene.width = scene.height = 16;
  VolumeSequence sequence(scene);
  MultiDeviceOptions options = layout({1, 1});
  options.adopted_devices = {&device};
  render_all(scene, sequence, options);
  const vk::MemoryCounts after = device.memory_counts();
  EXPECT_EQ(after.total.current, before.total.current);
  EXPECT_EQ(after.volume.current, 0u);
  EXPECT_GE(after.volume.peak, std::uint64_t(24 * 20 * 16) * 2);
}

// A budget under the largest brick (with its ghosts) can hold no brick whatever the residency: the
// refusal names the smallest budget that would, as --device-memory takes it (whole MiB).
TEST(DeviceBudgetLedger, BudgetUnderOneBrickNamesTheSmallestThatWorks) {
  Scene scene = testing::blobs_scene(2, {24, 20, 16});
  VolumeSequence sequence(scene);
  MultiDeviceOptions options = layout({2, 2});
  options.device_memory = 1000;  // bytes; each brick is several KB
  try {
    MultiDeviceRenderer renderer(testing::test_instance(), sequence, scene.transfer_function, options);
    FAIL() << "the budget was not checked";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("one brick with its ghost layers needs"), std::string::npos) << what;
    EXPECT_NE(what.find("the smallest budget that holds one brick is --device-memory 1;"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace strata
