// --debug bricks: the tint keeps alpha and premultiplication, and bricks get colours of their own.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <strata/composite/brick_tint.hpp>

namespace strata {
namespace {

PartialImage random_partial(int brick, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  PartialImage partial{brick, Rect{3, 4, 16, 8}, {}};
  for (std::size_t i = 0; i < partial.rect.area(); ++i) {
    const float a = unit(rng);
    partial.pixels.push_back({unit(rng) * a, unit(rng) * a, unit(rng) * a, a});
  }
  return partial;
}

TEST(BrickTint, KeepsAlphaAndStaysPremultiplied) {
  PartialImage before = random_partial(5, 1);
  PartialImage after = before;
  tint_partial(after, brick_colour(after.brick));
  ASSERT_EQ(after.pixels.size(), before.pixels.size());
  EXPECT_EQ(after.rect, before.rect);
  for (std::size_t i = 0; i < after.pixels.size(); ++i) {
    const glm::vec4 p = after.pixels[i];
    EXPECT_EQ(p.a, before.pixels[i].a);
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(std::isfinite(p[c]));
      EXPECT_GE(p[c], 0.0f);
      EXPECT_LE(p[c], p.a * (1.0f + 1e-6f)) << "pixel " << i << " channel " << c;
    }
  }
}

TEST(BrickTint, WhiteBecomesTheBricksColourAndTransparentStaysTransparent) {
  PartialImage partial{2, Rect{0, 0, 2, 1}, {{1, 1, 1, 1}, {0, 0, 0, 0}}};
  tint_partial(partial, brick_colour(2));
  const glm::vec3 colour = brick_colour(2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(partial.pixels[0][c], colour[c], 1e-6f);
  EXPECT_EQ(partial.pixels[1], glm::vec4(0.0f));
}

// Eight devices, eight bricks: each its own colour, so the partition is readable in the image.
TEST(BrickTint, TheBricksOfEightDevicesHaveDistinctColours) {
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b)
      EXPECT_GT(glm::length(brick_colour(a) - brick_colour(b)), 0.1f) << "bricks " << a << " and " << b;
  EXPECT_EQ(brick_colour(3), brick_colour(13));  // the palette repeats
}

}  // namespace
}  // namespace strata
