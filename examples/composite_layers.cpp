// Composites layers that another renderer made (premultiplied RGBA, each over a rectangle of the
// image) in visibility order with Strata's compositor alone: no Vulkan, no devices. First in one
// process, then across four "ranks" on threads with binary swap, which must give the same image.
//   composite_layers
#include <cstdio>
#include <thread>
#include <vector>

#include <strata/compositor.hpp>

namespace {

// A layer covering `rect`, one premultiplied colour with coverage `alpha`.
strata::PartialImage layer(int id, strata::Rect rect, glm::vec3 colour, float alpha) {
  strata::PartialImage p{id, rect, {}};
  p.pixels.assign(rect.area(), glm::vec4(colour * alpha, alpha));
  return p;
}

}  // namespace

int main() {
  const int width = 64, height = 48;
  std::vector<strata::PartialImage> layers = {layer(0, {0, 0, 40, 48}, {1, 0, 0}, 0.5f),
                                              layer(1, {20, 8, 44, 32}, {0, 1, 0}, 0.5f),
                                              layer(2, {10, 20, 30, 28}, {0, 0, 1}, 1.0f)};
  const std::vector<int> front_to_back = {1, 0, 2};  // the application's own depth order

  std::vector<const strata::PartialImage*> ordered;
  for (int id : front_to_back) ordered.push_back(&layers[std::size_t(id)]);
  const strata::Image one = strata::composite_front_to_back(ordered, width, height);

  // The same across 4 ranks: rank r holds layer r (rank 3 none); rank 0 gets the image.
  const int ranks = 4;
  strata::InProcessHub hub(ranks);
  strata::CompositeOrder order{front_to_back, {0, 1, 2}, {}};
  std::vector<strata::Image> results(ranks);
  {
    std::vector<std::jthread> threads;
    for (int r = 0; r < ranks; ++r)
      threads.emplace_back([&, r] {
        std::vector<strata::PartialImage> mine;
        if (r < 3) mine.push_back(layers[std::size_t(r)]);
        results[std::size_t(r)] = strata::make_strategy(strata::StrategyKind::binary_swap)(
            hub.rank(r), std::move(mine), order, width, height);
      });
  }
  const glm::vec4 c = one.at(25, 24);  // under all three layers: green over red over blue
  std::printf("strata %s: pixel (25, 24) = (%.3f, %.3f, %.3f, %.3f)\n", strata::version().c_str(), c.r, c.g, c.b, c.a);
  if (!(results[0].pixels == one.pixels)) {
    std::fprintf(stderr, "composite_layers: binary swap differs from the one-process composite\n");
    return 1;
  }
  std::printf("binary swap over %d ranks: the same image, bit for bit\n", ranks);
  return 0;
}
