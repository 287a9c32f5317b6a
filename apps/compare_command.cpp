// strata compare: the difference between two EXR images (max abs, RMSE, PSNR on linear RGBA), for
// scripts and tests. Exits 1 when a pixel of either image is NaN or Inf (always: no tolerance passes
// such an image), when --tolerance is exceeded, or when --min-difference is not reached.
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include "commands.hpp"
#include <strata/core/image_difference.hpp>
#include <strata/io/image_files.hpp>
#include "number_flags.hpp"
#include <strata/core/scene.hpp>

namespace strata::app {
namespace {

struct CompareOptions {
  std::string a, b;
  std::optional<double> tolerance;       // max abs must be at most this
  std::optional<double> min_difference;  // max abs must be at least this: a test that images differ
};

// Says on stderr which image holds NaN or Inf, how much and where first; true if it does.
bool report_non_finite(const Image& image, const std::string& path) {
  NonFinitePixels bad = non_finite_pixels(image);
  if (bad.count == 0) return false;
  std::cerr << "strata compare: " << path << ": " << bad.count << " of " << image.pixels.size()
            << " pixels are NaN or Inf (first at x " << bad.x << ", y " << bad.y << ")\n";
  return true;
}

int run_compare(const CompareOptions& options) {
  Image a = read_exr(options.a).image, b = read_exr(options.b).image;
  if (a.width != b.width || a.height != b.height)
    throw InputError(options.b + ": " + std::to_string(b.width) + "x" + std::to_string(b.height) + ", but " +
                     options.a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height));
  ImageDifference d = image_difference(a, b);
  std::cout << "max_abs " << d.max_abs << " rmse " << d.rmse << " psnr_db " << d.psnr_db() << "\n";
  bool non_finite = report_non_finite(a, options.a);
  non_finite = report_non_finite(b, options.b) || non_finite;
  if (non_finite) return kExitFailure;
  if (options.tolerance && !d.within(*options.tolerance)) return kExitFailure;
  if (options.min_difference && !(d.max_abs >= *options.min_difference)) return kExitFailure;
  return 0;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand("compare", "Difference of two EXR images (max abs, RMSE, PSNR)");
  sub->add_option("a", options->a, "First EXR")->required()->check(CLI::ExistingFile);
  sub->add_option("b", options->b, "Second EXR")->required()->check(CLI::ExistingFile);
  // A bound is a finite number >= 0: NaN would pass or fail every pair alike.
  sub->add_option("--tolerance", options->tolerance, "Exit with 1 when max abs exceeds this")
      ->check(finite_non_negative());
  sub->add_option("--min-difference", options->min_difference,
                  "Exit with 1 unless max abs is at least this (to check that two images differ)")
      ->check(finite_non_negative());
  return {sub, [options] { return run_compare(*options); }};
}

}  // namespace strata::app
