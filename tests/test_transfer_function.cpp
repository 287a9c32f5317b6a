#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <strata/core/preintegration.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/core/transfer_function.hpp>

namespace strata {
namespace {

TransferFunction three_points() {
  return TransferFunction({{0.0, {0.0, 0.0, 0.0}, 0.0}, {0.5, {1.0, 0.5, 0.0}, 10.0}, {1.0, {0.0, 1.0, 2.0}, 4.0}});
}

void expect_vec4_near(glm::dvec4 a, glm::dvec4 b) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a[i], b[i], 1e-12) << "component " << i;
}

TEST(TransferFunction, EvaluatesAtControlPoints) {
  TransferFunction tf = three_points();
  expect_vec4_near(tf.evaluate(0.0), {0.0, 0.0, 0.0, 0.0});
  expect_vec4_near(tf.evaluate(0.5), {1.0, 0.5, 0.0, 10.0});
  expect_vec4_near(tf.evaluate(1.0), {0.0, 1.0, 2.0, 4.0});
}

TEST(TransferFunction, InterpolatesLinearlyBetweenPoints) {
  TransferFunction tf = three_points();
  expect_vec4_near(tf.evaluate(0.25), {0.5, 0.25, 0.0, 5.0});
  expect_vec4_near(tf.evaluate(0.75), {0.5, 0.75, 1.0, 7.0});
  expect_vec4_near(tf.evaluate(0.6), {0.8, 0.6, 0.4, 8.8});
}

TEST(TransferFunction, ClampsOutsideFirstAndLastPoints) {
  TransferFunction tf({{0.2, {1.0, 0.0, 0.0}, 3.0}, {0.8, {0.0, 0.0, 1.0}, 5.0}});
  expect_vec4_near(tf.evaluate(0.0), {1.0, 0.0, 0.0, 3.0});
  expect_vec4_near(tf.evaluate(-7.0), {1.0, 0.0, 0.0, 3.0});
  expect_vec4_near(tf.evaluate(0.9), {0.0, 0.0, 1.0, 5.0});
  expect_vec4_near(tf.evaluate(3.0), {0.0, 0.0, 1.0, 5.0});
  expect_vec4_near(tf.evaluate(0.5), {0.5, 0.0, 0.5, 4.0});
}

TEST(TransferFunction, SinglePointIsConstant) {
  TransferFunction tf({{0.3, {0.1, 0.2, 0.3}, 7.0}});
  for (double v : {0.0, 0.3, 0.31, 1.0}) expect_vec4_near(tf.evaluate(v), {0.1, 0.2, 0.3, 7.0});
  EXPECT_EQ(tf.max_sigma(), 7.0);
}

TEST(TransferFunction, TableEndpointsAndMidpoint) {
  TransferFunction tf = three_points();
  std::vector<glm::vec4> table = tf.table(5);
  ASSERT_EQ(table.size(), 5u);
  EXPECT_EQ(table.front(), glm::vec4(0.0f, 0.0f, 0.0f, 0.0f));
  EXPECT_EQ(table[2], glm::vec4(1.0f, 0.5f, 0.0f, 10.0f));
  EXPECT_EQ(table.back(), glm::vec4(0.0f, 1.0f, 2.0f, 4.0f));
  EXPECT_NEAR(table[1].w, 5.0f, 1e-6f);
  EXPECT_EQ(tf.table(2).size(), 2u);
  EXPECT_EQ(tf.table(256)[255], glm::vec4(0.0f, 1.0f, 2.0f, 4.0f));
}

TEST(TransferFunction, TableNeedsTwoTexels) {
  EXPECT_THROW(three_points().table(1), std::invalid_argument);
  EXPECT_THROW(three_points().table(0), std::invalid_argument);
}

TEST(TransferFunction, MaxSigmaIsLargestPointSigma) { EXPECT_EQ(three_points().max_sigma(), 10.0); }

void expect_rejected(std::vector<ControlPoint> points, std::size_t point, const std::string& fragment) {
  try {
    TransferFunction tf(std::move(points));
    ADD_FAILURE() << "accepted; expected an error mentioning " << fragment;
  } catch (const TransferFunctionError& e) {
    EXPECT_EQ(e.point(), point) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(e.reason()), std::string::npos) << e.what();
  }
}

TEST(TransferFunction, RejectsInvalidPoints) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_rejected({}, TransferFunctionError::no_point, "no control points");
  expect_rejected({{0.5, {}, 0.0}, {0.5, {}, 0.0}}, 1, "strictly increasing");
  expect_rejected({{0.6, {}, 0.0}, {0.4, {}, 0.0}}, 1, "strictly increasing");
  expect_rejected({{-0.1, {}, 0.0}}, 0, "[0, 1]");
  expect_rejected({{0.0, {}, 0.0}, {1.5, {}, 0.0}}, 1, "[0, 1]");
  expect_rejected({{0.0, {0.0, -1.0, 0.0}, 0.0}}, 0, "colour");
  expect_rejected({{0.0, {}, -2.0}}, 0, "sigma");
  expect_rejected({{nan, {}, 0.0}}, 0, "finite");
  expect_rejected({{0.0, {inf, 0.0, 0.0}, 0.0}}, 0, "finite");
  expect_rejected({{0.0, {}, inf}}, 0, "finite");
}

// Regression: sigma 1e100 and colour 1e308 are finite doubles, passed, and gave NaN pixels on the GPU
// (Inf in the reference). What a float cannot hold, or what would overflow the radiance, is refused
// with the number in %g form.
TEST(TransferFunction, RejectsValuesAFloatRendererCannotHold) {
  expect_rejected({{0.0, {}, 0.0}, {1.0, {1.0, 1.0, 1.0}, 1e100}}, 1, "sigma 1e+100 exceeds 3.40282e+38");
  expect_rejected({{0.0, {}, 3.5e38}}, 0, "sigma 3.5e+38 exceeds");
  expect_rejected({{0.0, {1e308, 0.0, 0.0}, 1.0}}, 0, "colour 1e+308 exceeds 1e+30");
  expect_rejected({{0.0, {0.0, 0.0, 2e30}, 1.0}}, 0, "colour 2e+30 exceeds");
  expect_rejected({{0.0, {}, 0.0}, {0.1234567890123, {}, 0.0}, {0.1, {}, 0.0}}, 2, "0.1 follows 0.123457");
}

// Interpolating two texels at the largest float may round past it (and inf * 0 is NaN in the shader),
// so the GPU's tables, the transfer function's and the pre-integrated one, hold sigma up to 1e38.
TEST(TransferFunction, TablesOfTheLargestValuesInterpolateFinitely) {
  TransferFunction largest({{0.0, glm::dvec3(kMaxColor), kMaxSigma}, {1.0, glm::dvec3(kMaxColor), kMaxSigma}});
  for (const std::vector<glm::vec4>& table : {largest.table(16), preintegration_table(largest, 8)})
    for (const glm::vec4& texel : table) {
      EXPECT_EQ(texel.w, float(kMaxTableSigma));
      EXPECT_EQ(texel.r, float(kMaxColor));
      EXPECT_TRUE(std::isfinite(texel.w * 0.7f + texel.w * 0.3f + texel.w * 0.5f));
    }
  EXPECT_EQ(three_points().table(5)[2], glm::vec4(1.0f, 0.5f, 0.0f, 10.0f)) << "ordinary sigma untouched";
}

TEST(TransferFunction, ErrorsAreInvalidArgument) {
  EXPECT_THROW(TransferFunction({}), std::invalid_argument);
}

TEST(TransferFunction, NanEvaluatesToFirstPoint) {
  glm::dvec4 value = three_points().evaluate(std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(std::isnan(value[i]));
}

// The GPU table resolves the narrowest control-point interval with kTableTexelsPerInterval texels,
// from 4096 (smooth transfer functions: unchanged images) to 16384.
TEST(TransferTableSize, FollowsTheNarrowestInterval) {
  auto with_interval = [](double width) {
    return TransferFunction({{0.0, glm::dvec3(0.0), 0.0}, {0.5, glm::dvec3(1.0), 1.0}, {0.5 + width, glm::dvec3(0.0), 0.0},
                             {1.0, glm::dvec3(0.0), 0.0}});
  };
  EXPECT_EQ(transfer_table_size(TransferFunction({{0.0, glm::dvec3(0.0), 0.0}, {1.0, glm::dvec3(1.0), 1.0}})), 4096);
  EXPECT_EQ(transfer_table_size(with_interval(0.1)), 4096);
  EXPECT_EQ(transfer_table_size(with_interval(0.005)), 8192);   // 0.005 * 4095 = 20 texels: too few
  EXPECT_EQ(transfer_table_size(with_interval(0.0023)), 16384);  // the CT head's bone threshold
  EXPECT_EQ(transfer_table_size(with_interval(1e-9)), 16384);    // a step: the largest table
  for (double width : {0.1, 0.01, 0.004, 0.002}) {
    int n = transfer_table_size(with_interval(width));
    EXPECT_TRUE(n == kMaxTransferTableSize || width * (n - 1) >= kTableTexelsPerInterval) << width;
  }
}

}  // namespace
}  // namespace strata
