// png_diff: the largest per-channel difference between two 8-bit PNGs, in 1/255 steps, for the
// viewer's screenshot tests. A region of the first image (--crop-a) can be compared with the whole
// second one, e.g. the left half of a side-by-side screenshot with a left-eye render.
// Usage: png_diff A.png B.png [--crop-a X Y W H] [--max-diff N] [--min-diff N]
// Exit 0 when the difference is within [min, max] (default [0, 0]), 1 when not, 2 on bad input.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include <strata/core/image_difference.hpp>
#include <strata/io/image_files.hpp>
#include <strata/core/scene.hpp>

namespace {

struct Crop {
  int x = 0, y = 0, width = -1, height = -1;
};

// The PNG's own bytes again: read_png gives linear premultiplied colour, write_png's inverse.
int byte_of(const glm::vec4& pixel, int channel) {
  const double alpha = pixel.a;
  const double value = channel == 3 ? alpha : (alpha > 0.0 ? strata::srgb_encode(pixel[channel] / alpha) : 0.0);
  return int(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
}

int max_difference(const strata::Image& a, const Crop& crop, const strata::Image& b) {
  // Bytes decode to finite values; this keeps the rule of every comparison should that ever change.
  if (strata::non_finite_pixels(a).count > 0 || strata::non_finite_pixels(b).count > 0) return 256;
  if (crop.x + b.width > a.width || crop.y + b.height > a.height)
    throw std::invalid_argument("the region of the first image is outside it or not the second's size");
  int worst = 0;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, std::abs(byte_of(a.at(crop.x + x, crop.y + y), c) - byte_of(b.at(x, y), c)));
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: png_diff A.png B.png [--crop-a X Y W H] [--max-diff N] [--min-diff N]\n";
    return 2;
  }
  try {
    Crop crop;
    int max_allowed = -1, min_required = 0;  // -1: not given
    for (int i = 3; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--crop-a" && i + 4 < argc) {
        crop = {std::atoi(argv[i + 1]), std::atoi(argv[i + 2]), std::atoi(argv[i + 3]), std::atoi(argv[i + 4])};
        i += 4;
      } else if (flag == "--max-diff" && i + 1 < argc) {
        max_allowed = std::atoi(argv[++i]);
      } else if (flag == "--min-diff" && i + 1 < argc) {
        min_required = std::atoi(argv[++i]);
      } else {
        throw std::invalid_argument("unknown or incomplete argument " + flag);
      }
    }
    if (max_allowed < 0) max_allowed = min_required > 0 ? 255 : 0;  // only --min-diff: any larger difference
    const strata::Image a = strata::read_png(argv[1]), b = strata::read_png(argv[2]);
    if (crop.width < 0 && (a.width != b.width || a.height != b.height))
      throw std::invalid_argument("the images differ in size");
    if (crop.width >= 0 && (crop.width != b.width || crop.height != b.height))
      throw std::invalid_argument("the region is not the second image's size");
    const int difference = max_difference(a, crop, b);
    std::cout << "max difference " << difference << "/255 (allowed " << min_required << " to " << max_allowed << ")\n";
    return difference >= min_required && difference <= max_allowed ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "png_diff: " << e.what() << "\n";
    return 2;
  }
}
