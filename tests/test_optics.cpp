// The optical model's formulas (shaders/optics.h), in the float instantiation the shader runs and
// the double one the reference runs.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "optics.h"

namespace strata {
namespace {

TEST(StepAlpha, AccurateWithoutCancellationFromTinyToHugeDepths) {
  for (double tau = 1e-9; tau <= 1e3; tau *= 1.25) {
    double exact = -std::expm1(-tau);
    float alpha = shared::step_alpha(float(tau));
    ASSERT_TRUE(std::isfinite(alpha)) << tau;
    ASSERT_GT(alpha, 0.0f) << "alpha rounded to 0 at tau = " << tau;
    ASSERT_LE(alpha, 1.0f) << tau;
    EXPECT_NEAR(alpha, exact, 4e-7 * exact + 1e-7 * (1 - exact)) << "tau = " << tau;
    EXPECT_DOUBLE_EQ(shared::step_alpha(tau), exact);
  }
}

TEST(StepAlpha, TheNaiveFormulaFailsWhereOursHolds) {
  // Documents why step_alpha exists: 1 - exp(-1e-9) is exactly 0 in float.
  float tau = 1e-9f;
  EXPECT_EQ(1.0f - std::exp(-tau), 0.0f);
  EXPECT_NEAR(shared::step_alpha(tau), 1e-9f, 1e-15f);
}

TEST(StepAlpha, EdgeValues) {
  EXPECT_EQ(shared::step_alpha(0.0f), 0.0f);
  EXPECT_EQ(shared::step_alpha(std::numeric_limits<float>::infinity()), 1.0f);
  EXPECT_EQ(shared::step_alpha(1e30f), 1.0f);
  // Continuity across the series limit.
  float limit = float(STRATA_ALPHA_SERIES_LIMIT);
  EXPECT_NEAR(shared::step_alpha(std::nextafter(limit, 0.0f)), shared::step_alpha(limit), 2e-7f);
}

TEST(AccumulateSegment, HomogeneousSegmentsSumToTheClosedForm) {
  // Splitting a homogeneous chord into any segments gives c (1 - exp(-sigma L)).
  const double sigma = 2.5, length = 1.7;
  const glm::dvec3 color(0.2, 0.5, 0.9);
  for (int n : {1, 2, 7, 100, 10000}) {
    glm::dvec3 radiance(0.0);
    double depth = 0.0, error = 0.0, transmittance = 1.0;
    for (int i = 0; i < n; ++i)
      shared::accumulate_segment(radiance, depth, error, transmittance, color, sigma, length / n);
    double expected = 1.0 - std::exp(-sigma * length);
    EXPECT_NEAR(shared::step_alpha(depth), expected, 1e-12) << n;
    EXPECT_NEAR(radiance.z, color.z * expected, 1e-12) << n;
  }
}

TEST(AccumulateSegment, FrontToBackOrderMatters) {
  glm::vec3 radiance(0.0f);
  float depth = 0.0f, error = 0.0f, transmittance = 1.0f;
  shared::accumulate_segment(radiance, depth, error, transmittance, glm::vec3(1, 0, 0), 1e3f, 1.0f);  // opaque red
  shared::accumulate_segment(radiance, depth, error, transmittance, glm::vec3(0, 1, 0), 1e3f, 1.0f);  // hidden green
  EXPECT_NEAR(radiance.r, 1.0f, 1e-6f);
  EXPECT_NEAR(radiance.g, 0.0f, 1e-6f);
  EXPECT_TRUE(std::isfinite(depth));
}

TEST(AccumulateSegment, ThinFogOverAHundredThousandStepsMatchesTheClosedForm) {
  // sigma d = 1e-7 over 1e5 steps, in float as the shader runs it.
  float depth = 0.0f, error = 0.0f, transmittance = 1.0f;
  glm::vec3 radiance(0.0f);
  for (int i = 0; i < 100000; ++i)
    shared::accumulate_segment(radiance, depth, error, transmittance, glm::vec3(1.0f), 1e-2f, 1e-5f);
  double tau = 1e5 * double(1e-2f * 1e-5f);
  double exact = -std::expm1(-tau);
  EXPECT_NEAR(shared::step_alpha(depth) / exact, 1.0, 1e-5);
  EXPECT_NEAR(radiance.r / exact, 1.0, 1e-3);  // the radiance sum is not compensated: about 5e-4
  // What the compensation and the depth state avoid:
  float naive_depth = 0.0f, product = 1.0f;
  for (int i = 0; i < 100000; ++i) naive_depth += 1e-2f * 1e-5f, product *= 1.0f - 1e-2f * 1e-5f;
  EXPECT_GT(std::abs(shared::step_alpha(naive_depth) / exact - 1.0), 1e-4);
  EXPECT_GT(std::abs((1.0f - product) / exact - 1.0), 1e-2);
}

// Empty-space skipping (ray_cast.comp, skip_samples) replaces n >= 4 samples of sigma 0 by four: the
// zero-depth updates are not no-ops while the compensated sum carries an error term, but they must
// reach a fixed point within four. Checked in float, as the shader runs it, from many ray states.
TEST(AccumulateSegment, ZeroDepthUpdatesReachAFixedPointWithinFour) {
  uint32_t seed = 12345u;
  auto uniform = [&seed] { seed = seed * 1664525u + 1013904223u; return float(seed >> 8) / float(1 << 24); };
  int changed_by_first = 0;
  for (int ray = 0; ray < 20000; ++ray) {
    float depth = 0.0f, error = 0.0f, transmittance = 1.0f;
    glm::vec3 radiance(0.0f);
    int samples = 1 + int(uniform() * 60.0f);
    for (int i = 0; i < samples; ++i) {
      float sigma = uniform() < 0.3f ? 0.0f : std::pow(10.0f, -6.0f + 8.0f * uniform());
      shared::accumulate_segment(radiance, depth, error, transmittance, glm::vec3(uniform()), sigma,
                                 0.001f + 0.01f * uniform());
    }
    float before = depth;
    for (int i = 0; i < 4; ++i)
      shared::accumulate_segment(radiance, depth, error, transmittance, glm::vec3(0.0f), 0.0f, 0.0f);
    changed_by_first += depth != before;
    float d4 = depth, e4 = error, t4 = transmittance;
    glm::vec3 r4 = radiance;
    for (int i = 0; i < 8; ++i) {
      shared::accumulate_segment(radiance, depth, error, transmittance, glm::vec3(0.0f), 0.0f, 0.0f);
      ASSERT_EQ(depth, d4);
      ASSERT_EQ(error, e4);
      ASSERT_EQ(transmittance, t4);
      ASSERT_EQ(radiance, r4);
    }
  }
  std::printf("zero-depth updates changed the depth of %d of 20000 rays\n", changed_by_first);
}

TEST(Lattice, IndexOwnsTheSegmentAroundIt) {
  const double step = 0.3;
  for (double t : {0.0, 0.1, 0.149, 0.151, 1.0, 17.3}) {
    double k = shared::lattice_index_of(t, step);
    EXPECT_LE((k - 0.5) * step, t + 1e-12);
    EXPECT_GT(shared::lattice_segment_end(k, step), t);
  }
}

TEST(Termination, ComparesDepthAgainstThreshold) {
  double stop = -std::log(1e-3);
  EXPECT_FALSE(shared::ray_terminated(stop * 0.99, stop));
  EXPECT_TRUE(shared::ray_terminated(stop * 1.01, stop));
}

}  // namespace
}  // namespace strata
