#pragma once
// Random premultiplied partial images for compositor tests.
#include <random>

#include <strata/core/partial_image.hpp>

namespace strata::testing {

// Each pixel is transparent with probability `holes` (so run-length codes have runs to skip), else a
// random premultiplied colour.
inline PartialImage random_partial(int brick, Rect rect, std::mt19937& rng, float holes = 0.0f) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  PartialImage p{brick, rect, std::vector<glm::vec4>(rect.area())};
  for (glm::vec4& v : p.pixels) {
    float a = holes > 0.0f && unit(rng) < holes ? 0.0f : unit(rng);
    v = {unit(rng) * a, unit(rng) * a, unit(rng) * a, a};
  }
  return p;
}

}  // namespace strata::testing
