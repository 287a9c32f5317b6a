// strata compare: the difference between two EXR images (max abs, RMSE, PSNR on linear RGBA), for
// scripts and tests. Exits 1 when a pixel of either image is NaN or Inf (always: no tolerance passes
// such an image), when --tolerance is exceeded, or when --min-difference is not reached. --difference
// writes where they differ as an image, for people (docs/images/ shows some).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "commands.hpp"
#include <strata/core/image_difference.hpp>
#include <strata/io/image_files.hpp>
#include "number_flags.hpp"
#include "output_files.hpp"
#include "render_report.hpp"
#include <strata/core/scene.hpp>

namespace strata::app {
namespace {

struct CompareOptions {
  std::string a, b;
  std::optional<double> tolerance;       // max abs must be at most this
  std::optional<double> min_difference;  // max abs must be at least this: a test that images differ
  std::string difference;                // an image of the differences, .png or .exr; empty: none
  double difference_gain = 1.0;
  bool opaque_rgb = false;               // also the RGB RMSE over b's opaque pixels
};

// Says on stderr which image holds NaN or Inf, how much and where first; true if it does.
bool report_non_finite(const Image& image, const std::string& path) {
  NonFinitePixels bad = non_finite_pixels(image);
  if (bad.count == 0) return false;
  std::cerr << "strata compare: " << path << ": " << bad.count << " of " << image.pixels.size()
            << " pixels are NaN or Inf (first at x " << bad.x << ", y " << bad.y << ")\n";
  return true;
}

// Before the images are read, as `render` checks --out: nothing is written for a bad path.
void check_difference_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".exr" && ext != ".png")
    throw InputError("--difference " + path + ": unknown image format '" + ext + "' (use .exr or .png)");
  OutputSet::check_target("--difference", path);
}

// Written whatever the tolerance says (a failed comparison is when one wants to see it), never for
// images with NaN or Inf.
void write_difference(const CompareOptions& options, const Image& a, const Image& b) {
  OutputSet outputs;
  write_outputs(outputs, difference_image(a, b, options.difference_gain), glm::dvec4(0, 0, 0, 1), {options.difference});
  outputs.commit();
}

int run_compare(const CompareOptions& options) {
  if (!options.difference.empty()) check_difference_path(options.difference);
  Image a = read_exr(options.a).image, b = read_exr(options.b).image;
  if (a.width != b.width || a.height != b.height)
    throw InputError(options.b + ": " + std::to_string(b.width) + "x" + std::to_string(b.height) + ", but " +
                     options.a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height));
  ImageDifference d = image_difference(a, b);
  std::cout << "max_abs " << d.max_abs << " rmse " << d.rmse << " psnr_db " << d.psnr_db() << "\n";
  if (options.opaque_rgb) {
    MaskedDifference opaque = opaque_rgb_difference(a, b);
    std::cout << "opaque_rgb_rmse " << opaque.rmse << " over " << opaque.pixels << " pixels (alpha >= " << kOpaqueAlpha
              << " in " << options.b << ")\n";
  }
  bool non_finite = report_non_finite(a, options.a);
  non_finite = report_non_finite(b, options.b) || non_finite;
  if (non_finite) return kExitFailure;
  if (!options.difference.empty()) write_difference(options, a, b);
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
  sub->add_option("--difference", options->difference,
                  "Also write an image of where they differ (.png or .exr): per pixel the largest difference over "
                  "R, G, B and A, times --difference-gain, as grey up to white");
  sub->add_flag("--opaque-rgb", options->opaque_rgb,
                "Also print the RGB RMSE over the pixels the second image has opaque (alpha >= 0.99): the "
                "error inside surfaces, without the silhouette");
  sub->add_option("--difference-gain", options->difference_gain,
                  "Factor on the differences in the --difference image (default 1)")
      ->check(finite_positive());
  return {sub, [options] { return run_compare(*options); }};
}

}  // namespace strata::app
