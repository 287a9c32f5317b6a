#include "strata/composite/over.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace strata {

namespace {

// Below this many pixels a blend takes well under a millisecond; starting threads would cost more.
constexpr std::size_t kThreadedPixels = 256 * 1024;

std::string size_text(const Image& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height);
}

void require_same_size(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("blend_behind: image sizes differ: " + size_text(a) + " and " + size_text(b));
  if (a.pixels.size() != b.pixels.size() || a.pixels.size() != std::size_t(a.width) * std::size_t(a.height))
    throw std::invalid_argument("blend_behind: image pixel count does not match its size");
}

// A plain loop over over() itself, so the threaded result equals per-pixel over() bit for bit; after
// inlining, each pixel is one 4-wide multiply-add, which GCC and Clang vectorize.
void blend_range(glm::vec4* accumulated, const glm::vec4* behind, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) accumulated[i] = over(accumulated[i], behind[i]);
}

}  // namespace

void blend_behind(Image& accumulated, const Image& behind) {
  require_same_size(accumulated, behind);
  glm::vec4* acc = accumulated.pixels.data();
  const glm::vec4* back = behind.pixels.data();
  const std::size_t count = accumulated.pixels.size();
  const std::size_t rows = std::size_t(accumulated.height);
  const std::size_t workers = std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), rows);
  if (count <= kThreadedPixels || workers < 2) {
    blend_range(acc, back, 0, count);
    return;
  }
  // Whole rows per worker; this thread takes the last share. jthread joins even if a later start throws.
  const std::size_t width = std::size_t(accumulated.width);
  auto row_start = [&](std::size_t w) { return rows * w / workers * width; };
  std::vector<std::jthread> threads;
  threads.reserve(workers - 1);
  for (std::size_t w = 0; w + 1 < workers; ++w)
    threads.emplace_back(blend_range, acc, back, row_start(w), row_start(w + 1));
  blend_range(acc, back, row_start(workers - 1), count);
}

}  // namespace strata
