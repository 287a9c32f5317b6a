#include "strata/core/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace strata {

namespace {

// v / |v|, rescaled first where squaring v's components would overflow or underflow (1e300, 1e-300)
// and give an infinite or zero length. Zero stays zero.
glm::dvec3 unit(glm::dvec3 v) {
  double scale = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (scale == 0.0) return glm::dvec3(0.0);
  return glm::normalize(scale > 1e-150 && scale < 1e150 ? v : v / scale);
}

// Below this sine of the angle between up and the view direction, the image's right vector is
// numerical noise.
constexpr double kMinUpSine = 1e-9;

}  // namespace

std::string camera_problem(const Camera& camera) {
  glm::dvec3 view = camera.target - camera.eye;
  if (view == glm::dvec3(0.0)) return "camera: eye and target are the same point";
  if (camera.up == glm::dvec3(0.0)) return "camera.up: must not be the zero vector";
  if (glm::length(glm::cross(unit(view), unit(camera.up))) < kMinUpSine) return "camera: up is parallel to the view direction";
  if (camera.projection == Projection::perspective && !(camera.fov_y_deg > 0.0 && camera.fov_y_deg < 180.0))
    return "camera.fov_y_deg: must be in (0, 180)";
  if (camera.projection == Projection::orthographic && !(camera.ortho_height > 0.0)) return "camera.height: must be > 0";
  return {};
}

CameraRays camera_rays(const Camera& camera, int width, int height) {
  if (std::string problem = camera_problem(camera); !problem.empty()) throw std::invalid_argument(problem);
  glm::dvec3 forward = unit(camera.target - camera.eye);
  glm::dvec3 right = unit(glm::cross(forward, unit(camera.up)));
  glm::dvec3 up = glm::cross(right, forward);
  double aspect = double(width) / double(height);

  CameraRays rays{};
  rays.origin = camera.eye;
  rays.direction = forward;
  if (camera.projection == Projection::perspective) {
    double half_height = std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180.0);
    rays.direction_du = right * (half_height * aspect);
    rays.direction_dv = up * half_height;
  } else {
    rays.origin_du = right * (0.5 * camera.ortho_height * aspect);
    rays.origin_dv = up * (0.5 * camera.ortho_height);
  }
  return rays;
}

Ray pixel_ray(const CameraRays& rays, int x, int y, int width, int height) {
  glm::dvec2 uv = shared::pixel_to_image_plane(glm::dvec2(x, y) + 0.5, glm::dvec2(width, height));
  return {shared::ray_origin(rays.origin, rays.origin_du, rays.origin_dv, uv),
          shared::ray_direction(rays.direction, rays.direction_du, rays.direction_dv, uv)};
}

}  // namespace strata
