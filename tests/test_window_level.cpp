// Window and level (apps/viewer/window_level.hpp): the transfer function squeezed into a window reads,
// at every v, as the given function at the v the window takes there; the identity window is the
// function bit for bit; drags stay in range; a CT's window is said in HU through its range and rescale.
#include <gtest/gtest.h>

#include <strata/io/volume_file.hpp>
#include "viewer/window_level.hpp"

namespace strata::viewer {
namespace {

TransferFunction bands() {
  return TransferFunction({{0.0, glm::dvec3(0.0), 0.0},
                           {0.3, glm::dvec3(1.0, 0.5, 0.0), 2.0},
                           {0.5, glm::dvec3(0.0, 1.0, 0.0), 0.0},
                           {0.7, glm::dvec3(0.0, 0.0, 1.0), 5.0},
                           {1.0, glm::dvec3(1.0), 1.0}});
}

TEST(WindowLevel, IdentityKeepsTheFunctionBitForBit) {
  const TransferFunction tf = bands();
  const TransferFunction same = windowed(tf, {});
  ASSERT_EQ(same.points().size(), tf.points().size());
  for (std::size_t i = 0; i < tf.points().size(); ++i) {
    EXPECT_EQ(same.points()[i].value, tf.points()[i].value);
    EXPECT_EQ(same.points()[i].sigma, tf.points()[i].sigma);
  }
}

TEST(WindowLevel, ReadsAsTheGivenFunctionAtTheWindowedValue) {
  const TransferFunction tf = bands();
  for (const WindowLevel wl : {WindowLevel{0.25, 0.4}, WindowLevel{3.0, 0.5}, WindowLevel{0.1, 0.95},
                               WindowLevel{0.5, -0.2}, WindowLevel{1e-4, 0.5}}) {
    const TransferFunction moved = windowed(tf, wl);
    EXPECT_EQ(moved.points().front().value, 0.0);
    EXPECT_EQ(moved.points().back().value, 1.0);
    for (int i = 0; i <= 1000; ++i) {
      const double v = i / 1000.0;
      const glm::dvec4 want = tf.evaluate((v - wl.level) / wl.width + 0.5), got = moved.evaluate(v);
      for (int c = 0; c < 4; ++c)
        ASSERT_NEAR(got[c], want[c], 1e-9) << "W " << wl.width << " L " << wl.level << " v " << v;
    }
  }
}

TEST(WindowLevel, DragsWidenRightRaiseUpAndStayInRange) {
  WindowLevel wl = dragged({}, 100.0, 0.0, 100.0, 100.0);
  EXPECT_DOUBLE_EQ(wl.width, 16.0);
  wl = dragged({}, -50.0, -50.0, 100.0, 100.0);
  EXPECT_DOUBLE_EQ(wl.width, 0.25);
  EXPECT_DOUBLE_EQ(wl.level, 0.5 + 0.5 * 0.25);
  for (int i = 0; i < 100; ++i) wl = dragged(wl, -1e6, 1e6, 100.0, 100.0);
  EXPECT_GE(wl.width, 1e-4);
  EXPECT_GE(wl.level, -wl.width);
  windowed(bands(), wl);  // a valid function at the limits
}

TEST(ValueUnits, SaysACtWindowInHuAndAGeneratedOneInV) {
  // int16 stored as HU + 1024 (intercept -1024), the scene's range [-1000, 1000] HU.
  Volume ct;
  ct.type = VoxelType::int16;
  ct.integer_range = glm::dvec2(24.0, 2024.0);
  auto info = std::make_shared<VolumeFileInfo>();
  info->rescale = {1.0, -1024.0};
  info->units = "HU";
  ct.file_info = info;
  const ValueUnits hu(ct);
  EXPECT_NEAR(hu.value(0.0), -1000.0, 1e-9);
  EXPECT_NEAR(hu.value(1.0), 1000.0, 1e-9);
  EXPECT_EQ(hu.describe({0.2, 0.52}), "W 400 L 40 HU");
  EXPECT_EQ(ValueUnits(Volume{}).describe({0.25, 0.5}), "W 0.25 L 0.5");
}

}  // namespace
}  // namespace strata::viewer
