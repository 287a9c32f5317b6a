#include "strata/composite/model/active_fractions.hpp"

#include <algorithm>
#include <stdexcept>

#include "strata/composite/run_length_codec.hpp"

namespace strata::model {
namespace {

bool active(const glm::vec4& p) { return p.x != 0.0f || p.y != 0.0f || p.z != 0.0f || p.w != 0.0f; }

// The union of a group's active pixels and of its rects (exchange.cpp's flatten takes the bounding
// rectangle of the partials' rects, inactive pixels and all), as fractions of the image.
CoveragePoint group_fractions(const PartialImage* const* group, std::size_t count, int width, int height,
                              std::vector<char>& mask) {
  std::fill(mask.begin(), mask.end(), char(0));
  Rect rect;
  for (std::size_t g = 0; g < count; ++g) {
    const PartialImage& p = *group[g];
    rect = bounding_union(rect, p.rect);
    for (int y = p.rect.y; y < p.rect.y + p.rect.height; ++y)
      for (int x = p.rect.x; x < p.rect.x + p.rect.width; ++x)
        if (active(p.at(x, y))) mask[std::size_t(y) * std::size_t(width) + std::size_t(x)] = 1;
  }
  const double pixels = double(width) * double(height);
  const double on = double(std::count(mask.begin(), mask.end(), char(1)));
  return {0.0, on / pixels, double(rect.area()) / pixels};
}

}  // namespace

Coverage measure_coverage(const std::vector<const PartialImage*>& front_to_back, int width, int height,
                          std::string name, bool per_layer) {
  if (front_to_back.empty() || width < 1 || height < 1)
    throw std::invalid_argument("coverage: no partial images to measure");
  const std::size_t n = front_to_back.size();
  std::vector<char> mask(std::size_t(width) * std::size_t(height));
  Coverage coverage{std::move(name), {}, per_layer};
  for (std::size_t m = 1;; m = std::min(n, m * 2)) {
    CoveragePoint mean{per_layer ? double(m) : double(m) / double(n), 0.0, 0.0};
    std::size_t groups = 0;
    for (std::size_t at = 0; at + m <= n; at += m, ++groups) {
      const CoveragePoint f = group_fractions(front_to_back.data() + at, m, width, height, mask);
      mean.active += f.active;
      mean.rect += f.rect;
    }
    mean.active /= double(groups);
    mean.rect /= double(groups);
    // Zero would break the log-log interpolation; a fully transparent group is one pixel in the image.
    const double floor = 1.0 / (double(width) * double(height));
    mean.active = std::max(mean.active, floor);
    mean.rect = std::max(mean.rect, mean.active);
    coverage.points.push_back(mean);
    if (m == n) break;
  }
  return coverage;
}

}  // namespace strata::model
