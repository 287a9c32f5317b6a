#pragma once
// How far two images are apart, for every comparison Strata makes: `strata compare`, the bench sweep's
// errors, the step-error estimate and the tests. One rule for all of them: a NaN or Inf is never a small
// difference. std::max(x, NaN) is x and NaN > tolerance is false, so a plain maximum calls a NaN image
// perfect; here any non-finite value makes max_abs and rmse NaN. Not +inf: an image that is not finite
// has no difference, and NaN fails a test either way, "within 1e-5" (<=) as well as "differ" (>=).
// Plain functions and value types: any thread may call them on images it does not modify.
#include <cstddef>
#include <limits>

#include "strata/core/image.hpp"

namespace strata {

// Accumulates the differences of values, or differences given directly.
class DifferenceSum {
 public:
  void add(double a, double b) { add(a - b); }
  void add(double difference);
  std::size_t count() const { return count_; }
  std::size_t non_finite() const { return non_finite_; }  // how many added differences were NaN or Inf
  double max_abs() const;                                  // NaN once any difference was not finite
  double rmse() const;                                     // likewise; 0 when nothing was added

 private:
  double max_abs_ = 0.0, sum_of_squares_ = 0.0;
  std::size_t count_ = 0, non_finite_ = 0;
};

// The pixels of an image that hold a NaN or Inf in any channel: how many, and the first in row-major
// order (x and y are -1 when there is none).
struct NonFinitePixels {
  std::size_t count = 0;
  int x = -1, y = -1;
};
NonFinitePixels non_finite_pixels(const Image& image);

struct ImageDifference {
  double max_abs = 0.0;  // over every pixel and channel of linear premultiplied RGBA; NaN if not finite
  double rmse = 0.0;     // likewise
  std::size_t non_finite = 0;  // channel values that are NaN or Inf in either image
  double psnr_db() const;      // peak 1: +inf for equal images, NaN when a value is not finite
  // The images are finite and no channel differs by more than `tolerance`.
  bool within(double tolerance) const { return non_finite == 0 && max_abs <= tolerance; }
};
// Throws std::invalid_argument when the images differ in size.
ImageDifference image_difference(const Image& a, const Image& b);

// The RGB error inside surfaces: over the pixels `reference` has opaque (alpha >= min_alpha), the
// colour channels only. The whole-image RMSE is dominated by silhouettes, where a renderer that places
// the volume's edge half a voxel off (or stops rays early) differs most; this measure leaves them out,
// so two renderers are compared on both (docs/accuracy.md). RMSE NaN when a value is not finite, 0
// when no pixel is opaque. Throws std::invalid_argument when the images differ in size.
struct MaskedDifference {
  double rmse = 0.0;
  std::size_t pixels = 0;  // the opaque pixels it is over
};
inline constexpr double kOpaqueAlpha = 0.99;
MaskedDifference opaque_rgb_difference(const Image& image, const Image& reference, double min_alpha = kOpaqueAlpha);

// Where two images differ, for people: per pixel the largest absolute difference over the four channels
// times `gain`, at most 1, as opaque linear grey (a pixel NaN or Inf in either image is white, the
// largest difference). Throws std::invalid_argument when the images differ in size or `gain` is not a
// finite number > 0.
Image difference_image(const Image& a, const Image& b, double gain);

// Every value finite and equal bit for bit (a NaN image is never identical, even to itself).
bool bit_identical(const Image& a, const Image& b);

}  // namespace strata
