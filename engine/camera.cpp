#include "camera.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace strata {

CameraRays camera_rays(const Camera& camera, int width, int height) {
  glm::dvec3 view = camera.target - camera.eye;
  if (glm::length(view) == 0.0) throw std::invalid_argument("camera: eye and target are the same point");
  glm::dvec3 forward = glm::normalize(view);
  glm::dvec3 side = glm::cross(forward, camera.up);
  if (glm::length(side) < 1e-12 * glm::length(camera.up))
    throw std::invalid_argument("camera: up is parallel to the view direction");
  glm::dvec3 right = glm::normalize(side);
  glm::dvec3 up = glm::cross(right, forward);
  double aspect = double(width) / double(height);

  CameraRays rays{};
  rays.origin = camera.eye;
  rays.direction = forward;
  if (camera.projection == Projection::perspective) {
    if (!(camera.fov_y_deg > 0.0 && camera.fov_y_deg < 180.0))
      throw std::invalid_argument("camera: fov_y_deg must be in (0, 180)");
    double half_height = std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180.0);
    rays.direction_du = right * (half_height * aspect);
    rays.direction_dv = up * half_height;
  } else {
    if (!(camera.ortho_height > 0.0)) throw std::invalid_argument("camera: height must be > 0");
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
