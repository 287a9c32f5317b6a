#include "strata/partition/screen_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace strata {
namespace {

// Image-plane coordinates (u, v) of the ray through p, or nothing when p is at or behind the eye of
// a perspective camera. A perspective ray reaches p = o + s (d + u du + v dv) for s > 0; an
// orthographic one p = o + u du + v dv + s d. Either way a 3x3 linear solve.
std::optional<glm::dvec2> image_plane_of(const CameraRays& rays, glm::dvec3 p) {
  bool perspective = rays.origin_du == glm::dvec3(0.0) && rays.origin_dv == glm::dvec3(0.0);
  glm::dvec3 rhs = p - rays.origin;
  if (perspective) {
    glm::dvec3 s = glm::inverse(glm::dmat3(rays.direction, rays.direction_du, rays.direction_dv)) * rhs;
    if (!(s.x > 1e-12 * glm::length(rhs))) return std::nullopt;
    return glm::dvec2(s.y / s.x, s.z / s.x);
  }
  glm::dvec3 s = glm::inverse(glm::dmat3(rays.origin_du, rays.origin_dv, rays.direction)) * rhs;
  return glm::dvec2(s.x, s.y);
}

}  // namespace

Rect screen_footprint(const CameraRays& rays, int width, int height, glm::dvec3 lo, glm::dvec3 hi) {
  bool general = rays.origin_du != glm::dvec3(0.0) && rays.direction_du != glm::dvec3(0.0);
  Rect whole{0, 0, width, height};
  if (general) return whole;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (int corner = 0; corner < 8; ++corner) {
    glm::dvec3 c(corner & 1 ? hi.x : lo.x, corner & 2 ? hi.y : lo.y, corner & 4 ? hi.z : lo.z);
    std::optional<glm::dvec2> uv = image_plane_of(rays, c);
    if (!uv) return whole;
    // Pixel x has its centre at u = (x + 0.5) / width * 2 - 1; row y at v = 1 - (y + 0.5) / height * 2.
    double x = (uv->x + 1.0) * 0.5 * width - 0.5, y = (1.0 - uv->y) * 0.5 * height - 0.5;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  auto clamp_to = [](double v, int n) { return int(std::clamp(v, 0.0, double(n))); };
  int left = clamp_to(std::floor(x0) - 1.0, width), right = clamp_to(std::ceil(x1) + 2.0, width);
  int top = clamp_to(std::floor(y0) - 1.0, height), bottom = clamp_to(std::ceil(y1) + 2.0, height);
  return Rect{left, top, std::max(0, right - left), std::max(0, bottom - top)};
}

}  // namespace strata
