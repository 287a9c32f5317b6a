#include "strata/composite/synthetic_layer.hpp"

#include <algorithm>
#include <random>

namespace strata {

PartialImage synthetic_layer(int rank, int ranks, int size) {
  std::mt19937 rng(unsigned(rank * 7919 + size));
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const int w = size * 3 / 5, h = size * 3 / 5;
  const int x = (size - w) * rank / std::max(1, ranks - 1), y = (size - h) * (ranks - 1 - rank) / std::max(1, ranks - 1);
  PartialImage p{rank, Rect{x, y, w, h}, std::vector<glm::vec4>(std::size_t(w) * std::size_t(h), glm::vec4(0.0f))};
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double u = 2.0 * (i + 0.5) / w - 1.0, v = 2.0 * (j + 0.5) / h - 1.0;
      if (u * u + v * v > 1.0) continue;
      const float a = 0.2f + 0.5f * unit(rng);
      p.pixels[std::size_t(j) * std::size_t(w) + std::size_t(i)] = {a * unit(rng), a * unit(rng), a * unit(rng), a};
    }
  return p;
}

CompositeOrder identity_order(int ranks) {
  CompositeOrder order;
  for (int r = 0; r < ranks; ++r) order.front_to_back_bricks.push_back(r), order.brick_rank.push_back(r);
  return order;
}

}  // namespace strata
