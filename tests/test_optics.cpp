// The optical model's formulas (shaders/optics.h), in the float instantiation the shader runs and
// the double one the reference runs.
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <gtest/gtest.h>

#include <strata/shaders/optics.h>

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

// A ray's optical state as the shader and the reference carry it, in float or double.
template <class real>
struct RayState {
  glm::vec<3, real> radiance{0}, radiance_error{0};
  real depth = 0, depth_error = 0, transmittance = 1;

  void add(glm::vec<3, real> emission, real sigma, real length) {
    shared::accumulate_segment(radiance, radiance_error, depth, depth_error, transmittance, emission, sigma, length);
  }
  glm::vec<3, real> total() const { return shared::total_radiance(radiance, radiance_error); }
  real alpha() const { return shared::step_alpha(depth); }
  bool operator==(const RayState&) const = default;
};

TEST(AccumulateSegment, HomogeneousSegmentsSumToTheClosedForm) {
  // Splitting a homogeneous chord into any segments gives c (1 - exp(-sigma L)).
  const double sigma = 2.5, length = 1.7;
  const glm::dvec3 color(0.2, 0.5, 0.9);
  for (int n : {1, 2, 7, 100, 10000}) {
    RayState<double> ray;
    for (int i = 0; i < n; ++i) ray.add(color, sigma, length / n);
    double expected = 1.0 - std::exp(-sigma * length);
    EXPECT_NEAR(ray.alpha(), expected, 1e-12) << n;
    EXPECT_NEAR(ray.total().z, color.z * expected, 1e-12) << n;
  }
}

TEST(AccumulateSegment, FrontToBackOrderMatters) {
  RayState<float> ray;
  ray.add(glm::vec3(1, 0, 0), 1e3f, 1.0f);  // opaque red
  ray.add(glm::vec3(0, 1, 0), 1e3f, 1.0f);  // hidden green
  EXPECT_NEAR(ray.total().r, 1.0f, 1e-6f);
  EXPECT_NEAR(ray.total().g, 0.0f, 1e-6f);
  EXPECT_TRUE(std::isfinite(ray.depth));
}

TEST(AccumulateSegment, ThinFogOverAHundredThousandStepsMatchesTheClosedForm) {
  // sigma d = 1e-7 over 1e5 steps, in float as the shader runs it.
  RayState<float> ray;
  for (int i = 0; i < 100000; ++i) ray.add(glm::vec3(1.0f), 1e-2f, 1e-5f);
  double tau = 1e5 * double(1e-2f * 1e-5f);
  double exact = -std::expm1(-tau);
  EXPECT_NEAR(ray.alpha() / exact, 1.0, 1e-5);
  EXPECT_NEAR(ray.total().r / exact, 1.0, 1e-5);
  // What the compensation and the depth state avoid:
  float naive_depth = 0.0f, product = 1.0f;
  for (int i = 0; i < 100000; ++i) naive_depth += 1e-2f * 1e-5f, product *= 1.0f - 1e-2f * 1e-5f;
  EXPECT_GT(std::abs(shared::step_alpha(naive_depth) / exact - 1.0), 1e-4);
  EXPECT_GT(std::abs((1.0f - product) / exact - 1.0), 1e-2);
}

// Regression: thin fog's colour drifted by up to 1e-3 relative (red 0.99951 of what alpha said over
// 1e5 steps of 1e-7) while its alpha was exact, because the radiance was a plain float sum. The
// colour of a homogeneous medium must be as exact as its alpha: 1e-6 relative, every channel.
TEST(AccumulateSegment, ThinFogColourIsAsExactAsItsAlpha) {
  const glm::vec3 colour(0.7f, 0.3f, 1.0f);
  for (auto [steps, tau] : {std::pair{100000, 1e-7f}, {40000, 4e-7f}, {100000, 1e-9f}, {100000, 1e-5f}}) {
    RayState<float> ray;
    for (int i = 0; i < steps; ++i) ray.add(colour, tau * 1e3f, 1e-3f);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(ray.total()[c] / ray.alpha() / colour[c], 1.0, 1e-6) << steps << " steps of " << tau << ", channel " << c;
  }
}

// A sample that adds nothing (sigma 0: empty space, or another brick's sample of length 0) must leave
// the radiance sum exactly as it was, so skipping such samples changes no bit of it.
TEST(AccumulateSegment, AZeroTermLeavesTheCompensatedRadianceUnchanged) {
  uint32_t seed = 99u;
  auto uniform = [&seed] { seed = seed * 1664525u + 1013904223u; return float(seed >> 8) / float(1 << 24); };
  for (int ray = 0; ray < 20000; ++ray) {
    glm::vec3 sum(0.0f), error(0.0f);
    for (int i = 0, n = 1 + int(uniform() * 60.0f); i < n; ++i)
      shared::add_compensated(sum, error, glm::vec3(std::pow(10.0f, -9.0f + 9.0f * uniform())));
    glm::vec3 sum_before = sum, error_before = error;
    shared::add_compensated(sum, error, glm::vec3(0.0f));
    ASSERT_EQ(sum, sum_before);
    ASSERT_EQ(error, error_before);
  }
}

// A term larger than the sum so far (a dense sample behind thin fog) is recovered as exactly as a
// small one: the compensation orders the operands.
TEST(AccumulateSegment, CompensatedSumRecoversTermsLargerThanTheSum) {
  glm::vec3 sum(0.0f), error(0.0f);
  double exact = 0.0;
  for (int i = 0; i < 10000; ++i) {
    float term = i % 1000 == 999 ? 0.5f : 1e-7f;
    shared::add_compensated(sum, error, glm::vec3(term));
    exact += double(term);
  }
  EXPECT_NEAR(double(shared::total_radiance(sum, error).x) / exact, 1.0, 1e-7);
}

// Any sigma a float holds saturates. Sigma times a long segment overflows float to +inf, and the
// compensated depth sum then holds (inf - depth) - inf = NaN as its error; the ray must end there, as
// the shader's does (its termination depth is always finite: 3e38 with termination off), so neither
// the radiance nor alpha ever sees the NaN. The GPU's tables keep sigma at most 1e38
// (test_transfer_function.cpp), so a zero length never meets an infinite sigma.
TEST(AccumulateSegment, AnyFloatSigmaSaturatesWithoutNaN) {
  const float termination = 3.0e38f;  // ray_cast_setup.cpp's depth with termination off
  for (float sigma : {1e30f, 1e38f, std::numeric_limits<float>::max()})
    for (float length : {0.0f, 1e-30f, 0.5f, 10.0f, 1e30f}) {
      RayState<float> ray;
      ray.add(glm::vec3(0.25f), 0.0f, 0.1f);
      ray.add(glm::vec3(0.5f), sigma, length);
      for (int i = 0; i < 1000 && !shared::ray_terminated(ray.depth, termination); ++i)
        ray.add(glm::vec3(1.0f), sigma, length);
      glm::vec3 total = ray.total();
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(total[c])) << sigma << " " << length;
      ASSERT_FALSE(std::isnan(ray.alpha())) << sigma << " " << length;
      if (double(length) * double(sigma) >= 1e3) {
        EXPECT_EQ(ray.alpha(), 1.0f);
        EXPECT_EQ(total.r, 0.5f) << "the first dense sample hides the rest";
      }
      if (std::isinf(ray.depth)) {
        EXPECT_TRUE(shared::ray_terminated(ray.depth, termination)) << "inf ends the ray";
      }
    }
  RayState<double> ray;  // the reference: the depth stays finite in double
  ray.add(glm::dvec3(1.0), double(std::numeric_limits<float>::max()), 1e30);
  ray.add(glm::dvec3(1.0), double(std::numeric_limits<float>::max()), 1e30);
  EXPECT_TRUE(std::isfinite(ray.depth) && std::isfinite(ray.depth_error));
  EXPECT_EQ(ray.total().r, 1.0);
  EXPECT_EQ(ray.alpha(), 1.0);
}

// Empty-space skipping (ray_cast.comp, skip_samples) replaces n >= 4 samples of sigma 0 by four: the
// zero-depth updates are not no-ops while the compensated sum carries an error term, but they must
// reach a fixed point within four. Checked in float, as the shader runs it, from many ray states.
TEST(AccumulateSegment, ZeroDepthUpdatesReachAFixedPointWithinFour) {
  uint32_t seed = 12345u;
  auto uniform = [&seed] { seed = seed * 1664525u + 1013904223u; return float(seed >> 8) / float(1 << 24); };
  int changed_by_first = 0;
  for (int r = 0; r < 20000; ++r) {
    RayState<float> ray;
    int samples = 1 + int(uniform() * 60.0f);
    for (int i = 0; i < samples; ++i) {
      float sigma = uniform() < 0.3f ? 0.0f : std::pow(10.0f, -6.0f + 8.0f * uniform());
      ray.add(glm::vec3(uniform()), sigma, 0.001f + 0.01f * uniform());
    }
    float before = ray.depth;
    for (int i = 0; i < 4; ++i) ray.add(glm::vec3(0.0f), 0.0f, 0.0f);
    changed_by_first += ray.depth != before;
    const RayState<float> fixed = ray;
    for (int i = 0; i < 8; ++i) {
      ray.add(glm::vec3(0.0f), 0.0f, 0.0f);
      ASSERT_TRUE(ray == fixed);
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
