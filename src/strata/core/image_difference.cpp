#include "strata/core/image_difference.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace strata {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite_pixel(const glm::vec4& p) {
  return std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a);
}

std::string size_text(const Image& image) { return std::to_string(image.width) + "x" + std::to_string(image.height); }

}  // namespace

void DifferenceSum::add(double difference) {
  ++count_;
  if (!std::isfinite(difference)) {
    ++non_finite_;
    return;
  }
  max_abs_ = std::max(max_abs_, std::abs(difference));
  sum_of_squares_ += difference * difference;
}

double DifferenceSum::max_abs() const { return non_finite_ > 0 ? kNaN : max_abs_; }

double DifferenceSum::rmse() const {
  if (non_finite_ > 0) return kNaN;
  return count_ > 0 ? std::sqrt(sum_of_squares_ / double(count_)) : 0.0;
}

NonFinitePixels non_finite_pixels(const Image& image) {
  NonFinitePixels found;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    if (finite_pixel(image.pixels[i])) continue;
    if (found.count++ == 0 && image.width > 0) {
      found.x = int(i % std::size_t(image.width));
      found.y = int(i / std::size_t(image.width));
    }
  }
  return found;
}

double ImageDifference::psnr_db() const {
  if (non_finite > 0) return kNaN;
  return rmse > 0.0 ? 20.0 * std::log10(1.0 / rmse) : kInfinity;
}

MaskedDifference opaque_rgb_difference(const Image& image, const Image& reference, double min_alpha) {
  if (image.width != reference.width || image.height != reference.height)
    throw std::invalid_argument("opaque_rgb_difference: images of " + size_text(image) + " and " + size_text(reference));
  DifferenceSum sum;
  std::size_t pixels = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    // A NaN alpha is not >= min_alpha, but it must not pass unseen: it counts as a non-finite value.
    if (!std::isfinite(reference.pixels[i].a)) sum.add(kNaN);
    if (!(reference.pixels[i].a >= min_alpha)) continue;
    ++pixels;
    for (int c = 0; c < 3; ++c) sum.add(double(image.pixels[i][c]), double(reference.pixels[i][c]));
  }
  return {sum.rmse(), pixels};
}

ImageDifference image_difference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
    throw std::invalid_argument("image_difference: images of " + size_text(a) + " and " + size_text(b));
  DifferenceSum sum;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) sum.add(double(a.pixels[i][c]), double(b.pixels[i][c]));
  return {sum.max_abs(), sum.rmse(), sum.non_finite()};
}

Image difference_image(const Image& a, const Image& b, double gain) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
    throw std::invalid_argument("difference_image: images of " + size_text(a) + " and " + size_text(b));
  if (!(std::isfinite(gain) && gain > 0.0)) throw std::invalid_argument("difference_image: gain must be finite, > 0");
  Image out(a.width, a.height);
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    double largest = 0.0;
    for (int c = 0; c < 4; ++c) largest = std::max(largest, std::abs(double(a.pixels[i][c]) - double(b.pixels[i][c])));
    // Checked apart: std::max passes over a NaN difference, which would show as no difference at all.
    const bool finite = finite_pixel(a.pixels[i]) && finite_pixel(b.pixels[i]);
    const float grey = finite ? float(std::min(1.0, largest * gain)) : 1.0f;
    out.pixels[i] = {grey, grey, grey, 1.0f};
  }
  return out;
}

bool bit_identical(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size()) return false;
  if (a.pixels.empty()) return true;
  return non_finite_pixels(a).count == 0 &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)) == 0;
}

}  // namespace strata
