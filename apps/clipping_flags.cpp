#include "clipping_flags.hpp"

#include <algorithm>
#include <cmath>

#include <strata/core/errors.hpp>

namespace strata::app {
namespace {

// "a,b,c,...": exactly `count` finite numbers, else InputError "<flag>: expected <shape>, got ...".
std::vector<double> comma_numbers(const std::string& text, std::size_t count, const std::string& flag,
                                  const std::string& shape) {
  std::vector<double> numbers;
  std::size_t start = 0;
  bool ok = true;
  while (ok && start <= text.size()) {
    std::size_t end = std::min(text.find(',', start), text.size());
    std::string item = text.substr(start, end - start);
    std::size_t used = 0;
    try {
      numbers.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      ok = false;
    }
    ok = ok && used == item.size() && std::isfinite(numbers.back());
    start = end + 1;
  }
  if (!ok || numbers.size() != count)
    throw InputError(flag + ": expected " + shape + ", " + std::to_string(count) + " finite numbers, got \"" + text +
                     "\"");
  return numbers;
}

}  // namespace

void add_clipping_flags(CLI::App* command, ClippingFlags& flags) {
  command->add_option("--crop", flags.crop,
                      "Crop box x0,y0,z0,x1,y1,z1 in world coordinates (the volume centred at the origin): only "
                      "what lies inside is drawn (render.crop)");
  command->add_option("--clip", flags.clip,
                      "Clipping plane nx,ny,nz,d: what has dot(n, x) >= d stays, the rest is cut away; repeatable, "
                      "at most 6 (render.clip; replaces the scene's planes)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void apply_clipping_flags(const ClippingFlags& flags, Clipping& clip) {
  if (!flags.crop.empty()) {
    std::vector<double> c = comma_numbers(flags.crop, 6, "--crop", "x0,y0,z0,x1,y1,z1");
    clip.crop = CropBox{{c[0], c[1], c[2]}, {c[3], c[4], c[5]}};
  }
  if (flags.clip.empty()) return;
  clip.planes.clear();
  for (const std::string& text : flags.clip) {
    std::vector<double> p = comma_numbers(text, 4, "--clip", "nx,ny,nz,d");
    clip.planes.push_back({{p[0], p[1], p[2]}, p[3]});
  }
}

void name_clipping_flags(const ClippingFlags& flags, SettingNames& names) {
  if (!flags.crop.empty()) names.set_by_flag("render.crop", "--crop");
  if (!flags.clip.empty()) names.set_by_flag("render.clip", "--clip");
}

}  // namespace strata::app
