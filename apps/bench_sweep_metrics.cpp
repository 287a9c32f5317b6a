// strata bench sweep: image errors against the reference, on linear RGBA and on the 8-bit sRGB bytes
// that write_png stores (image_files.hpp's srgb8_pixels, the same conversion).
#include <cmath>
#include <limits>

#include "bench_sweep.hpp"
#include "image_files.hpp"

namespace strata::app::sweep {
namespace {

// Accumulates differences of values in [0, 1].
struct ErrorSum {
  double sum = 0.0, max_abs = 0.0;
  std::size_t count = 0;
  void add(double e) {
    sum += e * e;
    max_abs = std::max(max_abs, std::abs(e));
    ++count;
  }
  ErrorStats stats() const {
    double rmse = count > 0 ? std::sqrt(sum / double(count)) : 0.0;
    double psnr = rmse > 0.0 ? 20.0 * std::log10(1.0 / rmse) : std::numeric_limits<double>::infinity();
    return {rmse, max_abs, psnr};
  }
};

}  // namespace

ErrorStats linear_error(const Image& image, const Image& reference) {
  ErrorSum e;
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) e.add(double(image.pixels[i][c]) - double(reference.pixels[i][c]));
  return e.stats();
}

ErrorStats srgb8_error(const Image& image, const Image& reference, glm::dvec4 background) {
  std::vector<std::uint8_t> a = srgb8_pixels(image, background), b = srgb8_pixels(reference, background);
  ErrorSum e;
  for (std::size_t i = 0; i < a.size(); ++i) e.add((double(a[i]) - double(b[i])) / 255.0);
  return e.stats();
}

}  // namespace strata::app::sweep
