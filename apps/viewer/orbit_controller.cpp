#include "viewer/orbit_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strata::viewer {
namespace {

constexpr double kRadiansPerPixel = 0.25 * 3.14159265358979323846 / 180.0;
constexpr double kMaxElevation = 89.0 * 3.14159265358979323846 / 180.0;

}  // namespace

OrbitController::OrbitController(const Camera& start) : camera_(start) {
  const glm::dvec3 offset = start.eye - start.target;
  distance_ = glm::length(offset);
  up_ = glm::normalize(start.up);
  const glm::dvec3 across = offset - glm::dot(offset, up_) * up_;  // the offset's part across up
  if (!(distance_ > 0.0) || !(glm::length(across) > 1e-12 * distance_))
    throw std::invalid_argument("view: the camera must not sit on its target or look along its up vector");
  reference_ = glm::normalize(across);
  side_ = glm::cross(up_, reference_);
  elevation_ = std::asin(std::clamp(glm::dot(offset, up_) / distance_, -1.0, 1.0));
  // The eye is left as given, not recomputed from the angles: an unmoved view renders exactly the
  // scene's camera, as `strata render` does.
}

void OrbitController::place_eye() {
  const glm::dvec3 around = std::cos(azimuth_) * reference_ + std::sin(azimuth_) * side_;
  camera_.eye = camera_.target + distance_ * (std::cos(elevation_) * around + std::sin(elevation_) * up_);
  camera_.up = up_;
}

void OrbitController::orbit(glm::dvec2 pixels) {
  // Dragging right turns the scene right, so the eye goes the other way round; dragging down tilts
  // the top of the scene towards the viewer.
  azimuth_ -= pixels.x * kRadiansPerPixel;
  elevation_ = std::clamp(elevation_ + pixels.y * kRadiansPerPixel, -kMaxElevation, kMaxElevation);
  place_eye();
}

void OrbitController::zoom(double wheel_steps) {
  const double factor = std::pow(0.9, wheel_steps);
  if (camera_.projection == Projection::orthographic) camera_.ortho_height *= factor;
  distance_ *= factor;
  place_eye();
}

void OrbitController::pan(glm::dvec2 pixels, int viewport_height) {
  const double world_per_pixel =
      (camera_.projection == Projection::orthographic
           ? camera_.ortho_height
           : 2.0 * distance_ * std::tan(camera_.fov_y_deg * 3.14159265358979323846 / 360.0)) /
      double(std::max(1, viewport_height));
  const glm::dvec3 forward = glm::normalize(camera_.target - camera_.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, up_));
  const glm::dvec3 screen_up = glm::cross(right, forward);
  // Screen y grows downwards; the scene follows the cursor, so the target moves against it.
  camera_.target += world_per_pixel * (-pixels.x * right + pixels.y * screen_up);
  place_eye();
}

}  // namespace strata::viewer
