// The premultiplied over operator and blend_behind, which the sort-last compositor is built on.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include <strata/composite/over.hpp>

namespace strata {
namespace {

glm::vec4 random_premultiplied(std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float a = unit(rng);
  return {unit(rng) * a, unit(rng) * a, unit(rng) * a, a};
}

Image random_image(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  Image image(width, height);
  for (auto& p : image.pixels) p = random_premultiplied(rng);
  return image;
}

void expect_near(glm::vec4 a, glm::vec4 b, float tolerance) {
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], tolerance) << "component " << c;
}

TEST(Over, IsAssociative) {
  std::mt19937 rng(7);
  for (int i = 0; i < 10000; ++i) {
    const glm::vec4 a = random_premultiplied(rng), b = random_premultiplied(rng), c = random_premultiplied(rng);
    expect_near(over(over(a, b), c), over(a, over(b, c)), 1e-6f);
  }
}

TEST(Over, TransparentIsTheIdentity) {
  std::mt19937 rng(8);
  for (int i = 0; i < 1000; ++i) {
    const glm::vec4 p = random_premultiplied(rng);
    EXPECT_EQ(over(p, glm::vec4(0.0f)), p);
    EXPECT_EQ(over(glm::vec4(0.0f), p), p);
  }
}

TEST(Over, OpaqueFrontHidesTheBack) {
  std::mt19937 rng(9);
  for (int i = 0; i < 1000; ++i) {
    glm::vec4 front = random_premultiplied(rng);
    front.a = 1.0f;
    EXPECT_EQ(over(front, random_premultiplied(rng)), front);
  }
}

TEST(Over, KnownValue) {
  // Half-transparent red over opaque blue: half red, half blue, opaque.
  EXPECT_EQ(over({0.5f, 0.0f, 0.0f, 0.5f}, {0.0f, 0.0f, 1.0f, 1.0f}), glm::vec4(0.5f, 0.0f, 0.5f, 1.0f));
}

void expect_blend_matches_over(int width, int height) {
  Image accumulated = random_image(width, height, 10);
  const Image behind = random_image(width, height, 11);
  Image expected = accumulated;
  for (std::size_t i = 0; i < expected.pixels.size(); ++i) expected.pixels[i] = over(expected.pixels[i], behind.pixels[i]);
  blend_behind(accumulated, behind);
  ASSERT_EQ(accumulated.pixels.size(), expected.pixels.size());
  for (std::size_t i = 0; i < expected.pixels.size(); ++i)
    ASSERT_EQ(accumulated.pixels[i], expected.pixels[i]) << "pixel " << i;  // exactly, not nearly
}

TEST(BlendBehind, SmallImageEqualsPerPixelOver) { expect_blend_matches_over(67, 45); }

// Over 256k pixels, so the threaded path runs; odd sizes so row shares are uneven.
TEST(BlendBehind, LargeImageEqualsPerPixelOverExactly) { expect_blend_matches_over(1021, 517); }

TEST(BlendBehind, FewTallRowsStillCoverEveryPixel) { expect_blend_matches_over(300000, 1); }

TEST(BlendBehind, SizeMismatchThrows) {
  Image accumulated(4, 4);
  EXPECT_THROW(blend_behind(accumulated, Image(4, 5)), std::invalid_argument);
  EXPECT_THROW(blend_behind(accumulated, Image(5, 4)), std::invalid_argument);
}

TEST(BlendBehind, EmptyImagesAreFine) {
  Image accumulated;
  EXPECT_NO_THROW(blend_behind(accumulated, Image()));
}

}  // namespace
}  // namespace strata
