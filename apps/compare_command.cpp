// strata compare: the difference between two EXR images (max abs, RMSE, PSNR on linear RGBA), for
// scripts and tests; exits 1 when a tolerance is given and exceeded.
#include <cmath>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "number_flags.hpp"
#include "image_files.hpp"
#include "scene.hpp"

namespace strata::app {
namespace {

struct CompareOptions {
  std::string a, b;
  std::optional<double> tolerance;
};

int run_compare(const CompareOptions& options) {
  Image a = read_exr(options.a).image, b = read_exr(options.b).image;
  if (a.width != b.width || a.height != b.height)
    throw InputError(options.b + ": " + std::to_string(b.width) + "x" + std::to_string(b.height) + ", but " +
                     options.a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height));
  double max_abs = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 4; ++c) {
      double e = double(a.pixels[i][c]) - double(b.pixels[i][c]);
      max_abs = std::max(max_abs, std::abs(e));
      sum += e * e;
    }
  double rmse = std::sqrt(sum / (4.0 * double(std::max<std::size_t>(1, a.pixels.size()))));
  double psnr = rmse > 0 ? 20.0 * std::log10(1.0 / rmse) : INFINITY;
  std::cout << "max_abs " << max_abs << " rmse " << rmse << " psnr_db " << psnr << "\n";
  return options.tolerance && max_abs > *options.tolerance ? kExitFailure : 0;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand("compare", "Difference of two EXR images (max abs, RMSE, PSNR)");
  sub->add_option("a", options->a, "First EXR")->required()->check(CLI::ExistingFile);
  sub->add_option("b", options->b, "Second EXR")->required()->check(CLI::ExistingFile);
  sub->add_option("--tolerance", options->tolerance, "Exit with 1 when max abs exceeds this")
      ->check(finite_non_negative());
  return {sub, [options] { return run_compare(*options); }};
}

}  // namespace strata::app
