// strata bench sweep: image errors against the reference, on linear RGBA and on the 8-bit sRGB bytes
// that write_png stores (image_files.hpp's srgb8_pixels, the same conversion). A NaN or Inf in either
// image makes every error NaN (image_difference.hpp); the bytes alone would hide it, as PNG does.
#include <cmath>
#include <limits>

#include "bench_sweep.hpp"
#include <strata/core/image_difference.hpp>
#include <strata/io/image_files.hpp>

namespace strata::app::sweep {
namespace {

ErrorStats stats_of(const DifferenceSum& e) {
  double rmse = e.rmse();
  double psnr = rmse > 0.0 ? 20.0 * std::log10(1.0 / rmse) : std::numeric_limits<double>::infinity();
  return {rmse, e.max_abs(), psnr};
}

}  // namespace

ErrorStats linear_error(const Image& image, const Image& reference) {
  DifferenceSum e;
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) e.add(double(image.pixels[i][c]), double(reference.pixels[i][c]));
  return stats_of(e);
}

ErrorStats srgb8_error(const Image& image, const Image& reference, glm::dvec4 background) {
  std::vector<std::uint8_t> a = srgb8_pixels(image, background), b = srgb8_pixels(reference, background);
  DifferenceSum e;
  if (non_finite_pixels(image).count > 0 || non_finite_pixels(reference).count > 0)
    e.add(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < a.size(); ++i) e.add((double(a[i]) - double(b[i])) / 255.0);
  return stats_of(e);
}

}  // namespace strata::app::sweep
