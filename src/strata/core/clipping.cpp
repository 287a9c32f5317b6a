#include "strata/core/clipping.hpp"

#include <algorithm>
#include <cmath>

#include "strata/core/number_text.hpp"

#include "strata/shaders/rays.h"

namespace strata {

namespace {

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string text(glm::dvec3 v) { return "[" + number_text(v.x) + ", " + number_text(v.y) + ", " + number_text(v.z) + "]"; }

std::string crop_problem(const CropBox& crop) {
  if (!finite(crop.lo) || !finite(crop.hi)) return "render.crop: the corners must be finite numbers";
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a)
    if (!(crop.lo[a] < crop.hi[a]))
      return std::string("render.crop: min ") + text(crop.lo) + " is not below max " + text(crop.hi) + " in " +
             axes[a];
  return {};
}

}  // namespace

std::string clipping_problem(const Clipping& clipping) {
  if (clipping.crop)
    if (std::string problem = crop_problem(*clipping.crop); !problem.empty()) return problem;
  if (clipping.planes.size() > std::size_t(kMaxClipPlanes))
    return "render.clip: " + std::to_string(clipping.planes.size()) + " planes, at most " +
           std::to_string(kMaxClipPlanes);
  for (std::size_t i = 0; i < clipping.planes.size(); ++i) {
    const ClipPlane& plane = clipping.planes[i];
    const double length = glm::length(plane.normal);
    if (!finite(plane.normal) || !std::isfinite(length) || !(length > 0.0))
      return "render.clip: plane " + std::to_string(i) + "'s normal " + text(plane.normal) +
             " is not a finite, non-zero vector";
    if (!std::isfinite(plane.offset) || !std::isfinite(plane.offset / length))
      return "render.clip: plane " + std::to_string(i) + "'s offset " + number_text(plane.offset) +
             " is not a finite number";
  }
  return {};
}

ClipPlane unit_plane(const ClipPlane& plane) {
  const double length = glm::length(plane.normal);
  return {plane.normal / length, plane.offset / length};
}

bool box_clipped_away(const Clipping& clipping, glm::dvec3 lo, glm::dvec3 hi, double margin) {
  lo -= margin;
  hi += margin;
  if (clipping.crop) {
    const CropBox& c = *clipping.crop;
    for (int a = 0; a < 3; ++a)
      if (hi[a] <= c.lo[a] || lo[a] >= c.hi[a]) return true;
  }
  for (const ClipPlane& given : clipping.planes) {
    const ClipPlane plane = unit_plane(given);
    // The box's corner farthest along the normal: if even it is on the cut side, all of the box is.
    glm::dvec3 farthest;
    for (int a = 0; a < 3; ++a) farthest[a] = plane.normal[a] >= 0.0 ? hi[a] : lo[a];
    if (glm::dot(plane.normal, farthest) < plane.offset) return true;
  }
  return false;
}

bool clip_ray(const Clipping& clipping, glm::dvec3 o, glm::dvec3 d, double& t_enter, double& t_exit) {
  if (clipping.crop && !shared::clip_to_crop(o, d, clipping.crop->lo, clipping.crop->hi, t_enter, t_exit)) return false;
  for (const ClipPlane& given : clipping.planes) {
    const ClipPlane plane = unit_plane(given);
    if (!shared::clip_to_half_space(o, d, plane.normal, plane.offset, t_enter, t_exit)) return false;
  }
  return t_enter < t_exit;
}

}  // namespace strata
