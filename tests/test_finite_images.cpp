// NaN and Inf in images: every comparison fails on them (image_difference.hpp and the tests' own
// helpers), no writer stores them, and a partial image holding them is refused as bad input.
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include <strata/core/image_difference.hpp>
#include <strata/io/image_files.hpp>
#include <strata/io/partial_files.hpp>
#include <strata/core/render_error.hpp>
#include <strata/core/scene.hpp>
#include <strata/io/stereo_images.hpp>
#include "raw_exr.hpp"
#include "temp_dir.hpp"
#include "test_scenes.hpp"

namespace strata {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Image flat(float value, int width = 6, int height = 4) {
  Image image(width, height);
  for (glm::vec4& p : image.pixels) p = glm::vec4(value * 0.5f, value * 0.25f, value, value);
  return image;
}

Image with_pixel(Image image, int x, int y, glm::vec4 value) {
  image.at(x, y) = value;
  return image;
}

using testing::write_raw_exr;

// Regression: std::max drops NaN, so a NaN image compared with anything had max_abs 0 and passed
// every tolerance. Now neither a "within" nor a "differs" test passes it.
TEST(ImageDifference, ANaNOrInfImageFailsEveryComparison) {
  const Image good = flat(0.5f);
  for (float bad : {kNaN, kInf, -kInf}) {
    for (const Image& other : {good, with_pixel(good, 5, 3, glm::vec4(bad))}) {
      ImageDifference d = image_difference(with_pixel(good, 2, 1, glm::vec4(0.1f, bad, 0.2f, 0.3f)), other);
      EXPECT_GE(d.non_finite, 1u);
      EXPECT_FALSE(d.within(0.0));
      EXPECT_FALSE(d.within(1e30));
      EXPECT_FALSE(d.max_abs <= 1e30) << "a tolerance test passes";
      EXPECT_FALSE(d.max_abs >= 1e-3) << "a 'the images differ' test passes";
      EXPECT_FALSE(d.rmse <= 1e30);
      EXPECT_FALSE(d.psnr_db() >= 0.0);
    }
  }
  ImageDifference same = image_difference(good, good);
  EXPECT_TRUE(same.within(0.0));
  EXPECT_EQ(same.psnr_db(), std::numeric_limits<double>::infinity());
  EXPECT_THROW(image_difference(good, flat(0.5f, 4, 6)), std::invalid_argument);
}

TEST(ImageDifference, NonFinitePixelsAreCountedAndTheFirstIsLocated) {
  Image image = with_pixel(with_pixel(flat(0.25f), 4, 1, glm::vec4(kInf)), 1, 2, glm::vec4(0, 0, 0, kNaN));
  NonFinitePixels bad = non_finite_pixels(image);
  EXPECT_EQ(bad.count, 2u);
  EXPECT_EQ(bad.x, 4);
  EXPECT_EQ(bad.y, 1);
  EXPECT_EQ(non_finite_pixels(flat(std::numeric_limits<float>::max())).count, 0u);
}

TEST(ImageDifference, ANaNImageIsNotBitIdenticalEvenToItself) {
  Image nan = flat(kNaN);
  EXPECT_FALSE(bit_identical(nan, nan));
  EXPECT_TRUE(bit_identical(flat(0.5f), flat(0.5f)));
  EXPECT_FALSE(bit_identical(flat(0.5f), flat(0.25f)));
}

// strata compare --difference: the largest channel's difference times the gain, saturating at white;
// a NaN pixel is white, never black (std::max would pass over it).
TEST(ImageDifference, TheDifferenceImageShowsTheLargestChannelAndNaNAsWhite) {
  Image a = flat(0.5f), b = with_pixel(with_pixel(flat(0.5f), 1, 1, glm::vec4(0.25f, 0.125f, 0.5f, 0.52f)), 2, 2,
                                       glm::vec4(0.25f, kNaN, 0.5f, 0.5f));
  b = with_pixel(b, 3, 3, glm::vec4(0.25f, 0.125f, 0.5f, 0.9f));
  Image d = difference_image(a, b, 10.0);
  EXPECT_EQ(d.at(0, 0), glm::vec4(0, 0, 0, 1));
  EXPECT_NEAR(d.at(1, 1).r, 0.2f, 1e-6f);
  EXPECT_EQ(d.at(1, 1).a, 1.0f);
  EXPECT_EQ(d.at(2, 2), glm::vec4(1.0f));
  EXPECT_EQ(d.at(3, 3), glm::vec4(1.0f));  // 0.4 * 10 saturates
  EXPECT_THROW(difference_image(a, flat(0.5f, 4, 6), 1.0), std::invalid_argument);
  EXPECT_THROW(difference_image(a, a, 0.0), std::invalid_argument);
}

// The tests' own helpers (test_scenes.hpp) go through the same rule.
TEST(ImageDifference, TheTestHelpersFailOnNaN) {
  Image nan = with_pixel(flat(0.5f), 0, 0, glm::vec4(kNaN));
  EXPECT_FALSE(testing::compare(nan, flat(0.5f)).max_abs <= 1.0);
  EXPECT_FALSE(testing::compare(nan, flat(0.5f)).max_abs > 1e-3);
  double error = testing::max_abs_error(nan, [](int, int) { return glm::dvec4(0.25, 0.125, 0.5, 0.5); });
  EXPECT_FALSE(error <= 1.0);
  EXPECT_EQ(testing::max_abs_error(flat(0.5f), [](int, int) { return glm::dvec4(0.25, 0.125, 0.5, 0.5); }), 0.0);
}

// The step-error estimate of --stats (render_error.hpp) reported 0 for a NaN render.
// Inside surfaces only: the reference's opaque pixels, RGB only; a NaN in either image is NaN.
TEST(ImageDifference, OpaqueRgbErrorLeavesOutTranslucentPixelsAndSeesNaN) {
  Image reference(2, 1), image(2, 1);
  reference.at(0, 0) = {0.5f, 0.5f, 0.5f, 1.0f};
  reference.at(1, 0) = {0.1f, 0.1f, 0.1f, 0.5f};  // a silhouette pixel: left out
  image.at(0, 0) = {0.6f, 0.5f, 0.5f, 0.2f};      // its alpha differs too: not counted
  image.at(1, 0) = {0.9f, 0.9f, 0.9f, 0.5f};
  MaskedDifference d = opaque_rgb_difference(image, reference);
  EXPECT_EQ(d.pixels, 1u);
  EXPECT_NEAR(d.rmse, 0.1 / std::sqrt(3.0), 1e-7);
  image.at(0, 0).g = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(opaque_rgb_difference(image, reference).rmse));
  image.at(0, 0).g = 0.5f;
  reference.at(1, 0).a = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isnan(opaque_rgb_difference(image, reference).rmse));
}

TEST(ImageDifference, TheStepErrorEstimateOfANaNRenderIsNaN) {
  Image full = with_pixel(flat(0.5f), 3, 2, glm::vec4(kNaN));
  PartialImage half{0, Rect{0, 0, 6, 4}, flat(0.5f).pixels};
  StepErrorEstimate estimate = estimate_step_error(full, half);
  EXPECT_FALSE(estimate.rmse <= 1.0);
  EXPECT_FALSE(estimate.max_abs <= 1.0);
  EXPECT_EQ(estimate_step_error(flat(0.5f), half).max_abs, 0.0);
}

class FiniteImageWriters : public ::testing::Test {
 protected:
  testing::TempDir dir;

  // The writer must throw std::runtime_error naming the path and the count, and leave no file.
  template <class Write>
  void expect_refused(const std::string& name, Write write) {
    const std::filesystem::path path = dir / name;
    try {
      write(path);
      ADD_FAILURE() << name << ": a NaN image was written";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string()), std::string::npos) << what;
      EXPECT_NE(what.find("2 NaN or Inf pixels (first at x 1, y 0)"), std::string::npos) << what;
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << name;
  }
};

// Regression: a NaN render was written as a transparent PNG (and a NaN EXR) with exit 0.
TEST_F(FiniteImageWriters, NoWriterStoresNaNOrInf) {
  const Image bad = with_pixel(with_pixel(flat(0.5f), 1, 0, glm::vec4(kNaN)), 3, 2, glm::vec4(0, kInf, 0, 1));
  const Image good = flat(0.5f);
  expect_refused("a.exr", [&](const auto& path) { write_exr(bad, path); });
  expect_refused("a.png", [&](const auto& path) { write_png(bad, glm::dvec4(0.0), path); });
  expect_refused("left.exr", [&](const auto& path) { write_multiview_exr(bad, good, path); });
  expect_refused("right.exr", [&](const auto& path) { write_multiview_exr(good, bad, path); });
  PartialImage partial{0, Rect{0, 0, bad.width, bad.height}, bad.pixels};
  PartialMetadata metadata;
  metadata.image_width = bad.width;
  metadata.image_height = bad.height;
  expect_refused("partial.exr", [&](const auto& path) { write_partial_exr(partial, metadata, path); });
  EXPECT_NO_THROW(write_exr(good, dir / "good.exr"));
  EXPECT_NO_THROW(write_png(good, glm::dvec4(0.0), dir / "good.png"));
}

// A partial file with NaN pixels (not one Strata wrote) is bad input for `strata composite`.
TEST_F(FiniteImageWriters, APartialImageHoldingNaNIsRefusedAsBadInput) {
  const Image good = flat(0.5f);
  PartialImage partial{0, Rect{0, 0, good.width, good.height}, good.pixels};
  PartialMetadata metadata;
  metadata.image_width = good.width;
  metadata.image_height = good.height;
  metadata.set = PartialSet{new_render_id(), "", 1, {0}};
  write_partial_exr(partial, metadata, dir / "good.exr");
  ExrImage exr = read_exr(dir / "good.exr");
  ASSERT_NO_THROW(read_partial_exr(dir / "good.exr"));
  write_raw_exr(with_pixel(good, 2, 3, glm::vec4(kNaN)), dir / "nan.exr", exr.attributes);
  try {
    read_partial_exr(dir / "nan.exr");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.exr: 1 pixels are NaN or Inf (first at x 2, y 3)"), std::string::npos)
        << e.what();
  }
  // Its attributes are numbers too: a NaN eye or background would order or colour every pixel wrongly.
  std::map<std::string, std::string> attributes = exr.attributes;
  attributes["strata.background"] = "0 0 nan 1";
  write_raw_exr(good, dir / "nan_background.exr", attributes);
  EXPECT_THROW(read_partial_exr(dir / "nan_background.exr"), InputError);
}

}  // namespace
}  // namespace strata
