#include "strata/core/preintegration.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace strata {

glm::dvec4 preintegrated(const TransferFunction& tf, double front, double back) {
  double lo = std::clamp(std::min(front, back), 0.0, 1.0), hi = std::clamp(std::max(front, back), 0.0, 1.0);
  if (!(hi > lo)) return tf.evaluate(lo);
  // Summed piece by piece rather than as differences of running integrals, which would cancel when
  // front and back are close.
  std::vector<double> cuts{lo};
  for (const ControlPoint& p : tf.points())
    if (p.value > lo && p.value < hi) cuts.push_back(p.value);
  cuts.push_back(hi);
  double depth = 0.0;
  glm::dvec3 weighted(0.0);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    glm::dvec4 a = tf.evaluate(cuts[i]), b = tf.evaluate(cuts[i + 1]);
    double length = cuts[i + 1] - cuts[i];
    depth += length * (a.w + b.w) / 2.0;
    weighted += length / 6.0 * (2.0 * glm::dvec3(a) * a.w + glm::dvec3(a) * b.w + glm::dvec3(b) * a.w +
                                2.0 * glm::dvec3(b) * b.w);
  }
  glm::dvec3 color = depth > 0.0 ? weighted / depth : glm::dvec3(tf.evaluate((lo + hi) / 2.0));
  return {color, depth / (hi - lo)};
}

std::vector<glm::vec4> preintegration_table(const TransferFunction& tf, int n) {
  if (n < 2) throw std::invalid_argument("preintegration_table: need n >= 2, got " + std::to_string(n));
  std::vector<glm::vec4> texels(std::size_t(n) * std::size_t(n));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      texels[std::size_t(y) * std::size_t(n) + std::size_t(x)] =
          table_texel(preintegrated(tf, double(x) / double(n - 1), double(y) / double(n - 1)));
  return texels;
}

}  // namespace strata
