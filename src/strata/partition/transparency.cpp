#include "strata/partition/transparency.hpp"

#include <algorithm>
#include <cmath>

#include "strata/core/preintegration.hpp"
#include "strata/core/ray_cast_setup.hpp"

namespace strata {

Transparency::Transparency(const TransferFunction& tf)
    : point_texels_(transfer_table_size(tf)),
      opaque_points_(std::size_t(point_texels_) + 1, 0),
      opaque_at_(std::size_t(kPreintegrationTableSize) + 1, 0),
      opaque_between_(std::size_t(kPreintegrationTableSize), 0) {
  // The point table exactly as uploaded (RayCaster), so the test is about the texels the shader reads.
  const std::vector<glm::vec4> table = tf.table(point_texels_);
  for (std::size_t i = 0; i < table.size(); ++i) opaque_points_[i + 1] = opaque_points_[i] + (table[i].w != 0.0f);
  const int n = kPreintegrationTableSize;
  auto position = [n](int i) { return double(i) / double(n - 1); };
  for (int i = 0; i < n; ++i) {
    const std::size_t k = std::size_t(i);
    opaque_at_[k + 1] = opaque_at_[k] + (tf.evaluate(position(i)).w != 0.0);
    if (i + 1 < n) opaque_between_[k + 1] = opaque_between_[k] + (max_sigma_in(tf, position(i), position(i + 1)) != 0.0);
  }
}

Transparency::TexelSpan Transparency::texels_of_range(double lo, double hi, int n) {
  auto texel = [n](double v) { return int(std::floor(std::clamp(v, 0.0, 1.0) * double(n - 1))); };
  return {std::max(texel(lo) - 1, 0), std::min(texel(hi) + 2, n - 1)};
}

Transparency::TexelSpan Transparency::texels_of_value(float v, int n) {
  float x = std::clamp(v, 0.0f, 1.0f) * float(n - 1);
  int i = std::min(int(x), n - 2);
  return {i, x - float(i) == 0.0f ? i : i + 1};
}

bool Transparency::points_empty(TexelSpan t) const {
  return opaque_points_[std::size_t(t.last) + 1] == opaque_points_[std::size_t(t.first)];
}

// Sigma is 0 on [p_first, p_last] when it is 0 at each position and on each interval between them.
bool Transparency::segments_empty(TexelSpan t) const {
  const std::size_t first = std::size_t(t.first), last = std::size_t(t.last);
  return opaque_at_[last + 1] == opaque_at_[first] && opaque_between_[last] == opaque_between_[first];
}

// A NaN bound (never made by the callers, who widen a non-finite voxel's range to everything) is
// never transparent.
bool Transparency::points_transparent(double lo, double hi) const {
  if (std::isnan(lo) || std::isnan(hi)) return false;
  return points_empty(texels_of_range(std::min(lo, hi), std::max(lo, hi), point_texels_));
}

bool Transparency::segments_transparent(double lo, double hi) const {
  if (std::isnan(lo) || std::isnan(hi)) return false;
  return segments_empty(texels_of_range(std::min(lo, hi), std::max(lo, hi), kPreintegrationTableSize));
}

bool Transparency::point_value_transparent(float v) const {
  return points_empty(texels_of_value(v, point_texels_));
}

bool Transparency::segment_value_transparent(float v) const {
  return segments_empty(texels_of_value(v, kPreintegrationTableSize));
}

}  // namespace strata
