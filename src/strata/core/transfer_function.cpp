#include "strata/core/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace strata {

namespace {

std::string describe(std::size_t point, const std::string& reason) {
  if (point == TransferFunctionError::no_point) return "transfer function: " + reason;
  return "transfer function point " + std::to_string(point) + ": " + reason;
}

// %g style: short, so a range error never prints 300 digits.
std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

void check_point(const ControlPoint& p, std::size_t i) {
  if (!std::isfinite(p.value)) throw TransferFunctionError(i, "value is not finite");
  if (p.value < 0.0 || p.value > 1.0)
    throw TransferFunctionError(i, "value must be in [0, 1], got " + number(p.value));
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(p.color[c])) throw TransferFunctionError(i, "colour is not finite");
    if (p.color[c] < 0.0)
      throw TransferFunctionError(i, "colour must be >= 0, got " + number(p.color[c]));
    if (p.color[c] > kMaxColor)
      throw TransferFunctionError(i, "colour " + number(p.color[c]) + " exceeds " + number(kMaxColor) +
                                         " (the radiance must stay finite in float)");
  }
  if (!std::isfinite(p.sigma)) throw TransferFunctionError(i, "sigma is not finite");
  if (p.sigma < 0.0) throw TransferFunctionError(i, "sigma must be >= 0, got " + number(p.sigma));
  if (p.sigma > kMaxSigma)
    throw TransferFunctionError(i, "sigma " + number(p.sigma) + " exceeds " + number(kMaxSigma) + ", the largest float");
}

glm::dvec4 as_vec4(const ControlPoint& p) { return glm::dvec4(p.color, p.sigma); }

}  // namespace

TransferFunctionError::TransferFunctionError(std::size_t point, const std::string& reason)
    : std::invalid_argument(describe(point, reason)), point_(point), reason_(reason) {}

TransferFunction::TransferFunction(std::vector<ControlPoint> points) : points_(std::move(points)) {
  if (points_.empty()) throw TransferFunctionError(TransferFunctionError::no_point, "no control points");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    check_point(points_[i], i);
    if (i > 0 && !(points_[i].value > points_[i - 1].value)) {
      throw TransferFunctionError(i, "values must be strictly increasing, but " + number(points_[i].value) +
                                         " follows " + number(points_[i - 1].value));
    }
  }
}

glm::dvec4 TransferFunction::evaluate(double v) const {
  // Written so that NaN lands on the first point rather than propagating into a table or image.
  if (!(v > points_.front().value)) return as_vec4(points_.front());
  if (v >= points_.back().value) return as_vec4(points_.back());
  auto above = std::upper_bound(points_.begin(), points_.end(), v,
                                [](double x, const ControlPoint& p) { return x < p.value; });
  const ControlPoint& b = *above;
  const ControlPoint& a = *(above - 1);
  double t = (v - a.value) / (b.value - a.value);
  return glm::mix(as_vec4(a), as_vec4(b), t);
}

glm::vec4 table_texel(glm::dvec4 optical) {
  return glm::vec4(glm::dvec4(glm::dvec3(optical), std::min(optical.w, kMaxTableSigma)));
}

std::vector<glm::vec4> TransferFunction::table(int n) const {
  if (n < 2) throw std::invalid_argument("TransferFunction::table: need n >= 2, got " + std::to_string(n));
  std::vector<glm::vec4> texels(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) texels[std::size_t(i)] = table_texel(evaluate(double(i) / double(n - 1)));
  return texels;
}

double TransferFunction::max_sigma() const {
  // Piecewise linear, so the maximum is at a control point.
  double result = 0.0;
  for (const ControlPoint& p : points_) result = std::max(result, p.sigma);
  return result;
}

double max_sigma_in(const TransferFunction& tf, double lo, double hi) {
  if (hi < lo) std::swap(lo, hi);
  double result = std::max(tf.evaluate(lo).w, tf.evaluate(hi).w);
  for (const ControlPoint& p : tf.points())
    if (p.value > lo && p.value < hi) result = std::max(result, p.sigma);
  return result;
}

}  // namespace strata
