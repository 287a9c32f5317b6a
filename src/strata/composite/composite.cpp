#include "strata/composite/composite.hpp"

#include <algorithm>
#include <thread>
#include <vector>

#include "strata/composite/over.hpp"

namespace strata {
namespace {

// Blends rows [first, last) of every partial into `out`, which starts transparent.
void composite_rows(std::span<const PartialImage* const> partials, Image& out, int first, int last) {
  for (const PartialImage* partial : partials) {
    const Rect& r = partial->rect;
    int y0 = std::max(first, r.y), y1 = std::min(last, r.y + r.height);
    for (int y = y0; y < y1; ++y) {
      glm::vec4* dst = &out.at(r.x, y);
      const glm::vec4* src = &partial->pixels[std::size_t(y - r.y) * std::size_t(r.width)];
      // The accumulated image is in front of the partial: front-to-back "under" is acc over src.
      for (int x = 0; x < r.width; ++x) dst[x] = over(dst[x], src[x]);
    }
  }
}

}  // namespace

void composite_front_to_back(std::span<const PartialImage* const> front_to_back, Image& out, int width, int height,
                             int threads) {
  std::vector<const PartialImage*> partials;
  for (const PartialImage* p : front_to_back)
    if (p != nullptr && !p->rect.empty()) partials.push_back(p);
  if (out.width != width || out.height != height) out = Image(width, height);
  int count = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  count = std::clamp(count, 1, std::max(1, height));
  // Interleaved bands of rows balance the work: footprints cluster near the image centre.
  const int band = 16;
  std::vector<std::jthread> workers;
  for (int t = 0; t < count; ++t)
    workers.emplace_back([&, t] {
      for (int y = t * band; y < height; y += count * band) {
        int last = std::min(height, y + band);
        std::fill(&out.at(0, y), &out.at(0, y) + std::size_t(last - y) * std::size_t(width), glm::vec4(0.0f));
        composite_rows(partials, out, y, last);
      }
    });
}

Image composite_front_to_back(std::span<const PartialImage* const> front_to_back, int width, int height,
                              int threads) {
  Image out;
  composite_front_to_back(front_to_back, out, width, height, threads);
  return out;
}

std::size_t partial_bytes(std::span<const PartialImage* const> partials) {
  std::size_t bytes = 0;
  for (const PartialImage* p : partials)
    if (p != nullptr) bytes += p->rect.area() * sizeof(glm::vec4);
  return bytes;
}

}  // namespace strata
