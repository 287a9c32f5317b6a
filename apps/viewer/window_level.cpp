#include "viewer/window_level.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <strata/io/volume_file.hpp>

namespace strata::viewer {
namespace {

constexpr double kWidthPerWindowDrag = 16.0;
constexpr double kNarrowest = 1e-4, kWidest = 16.0;

// The windowed function at v is the given one at the v the window takes there.
ControlPoint point_at(const TransferFunction& tf, WindowLevel wl, double v) {
  const glm::dvec4 optical = tf.evaluate((v - wl.level) / wl.width + 0.5);
  return {v, glm::dvec3(optical), optical.w};
}

}  // namespace

WindowLevel dragged(WindowLevel wl, double dx, double dy, double window_width, double window_height) {
  wl.width = std::clamp(wl.width * std::pow(kWidthPerWindowDrag, dx / std::max(1.0, window_width)), kNarrowest,
                        kWidest);
  wl.level -= dy / std::max(1.0, window_height) * wl.width;  // screen y grows downwards
  wl.level = std::clamp(wl.level, -wl.width, 1.0 + wl.width);
  return wl;
}

TransferFunction windowed(const TransferFunction& tf, WindowLevel wl) {
  if (wl.identity()) return tf;  // bit for bit the function given: the scene's own pixels
  std::vector<ControlPoint> cut{point_at(tf, wl, 0.0)};
  for (ControlPoint p : tf.points()) {
    p.value = wl.level + (p.value - 0.5) * wl.width;
    if (p.value > cut.back().value && p.value < 1.0) cut.push_back(p);  // strictly increasing, inside (0, 1)
  }
  cut.push_back(point_at(tf, wl, 1.0));
  return TransferFunction(std::move(cut));
}

ValueUnits::ValueUnits(const Volume& volume) {
  if (!volume.file_info) return;  // generated: v is all there is
  // v = stored * scale + offset (the scene's range folded in), and the file's value is stored * slope +
  // intercept: so a file's value is linear in v.
  const ValueMap map = volume.value_map();
  const Rescale& rescale = volume.file_info->rescale;
  per_v_ = rescale.slope / map.scale;
  at_zero_ = rescale.intercept - map.offset * per_v_;
  file_values_ = true;
  name_ = volume.file_info->units;
}

std::string ValueUnits::describe(WindowLevel wl) const {
  char text[96];
  std::snprintf(text, sizeof text, "W %.4g L %.4g%s%s", width(wl.width), value(wl.level), name_.empty() ? "" : " ",
                name_.c_str());
  return text;
}

}  // namespace strata::viewer
