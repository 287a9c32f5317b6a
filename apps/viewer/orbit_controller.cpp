#include "viewer/orbit_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace strata::viewer {
namespace {

constexpr double kRadiansPerPixel = 0.25 * std::numbers::pi / 180.0;
constexpr double kMaxElevation = 89.0 * std::numbers::pi / 180.0;
// Zoom limits in volume diagonals. Nearer than a thousandth the eye is inside a voxel; farther than
// a thousand the volume is under a pixel. Both keep eye != target in double, and keep the smallest
// step the renderer accepts (smallest_step: the farthest corner / 2^24) far below the diagonal.
constexpr double kNearest = 1e-3, kFarthest = 1e3;

}  // namespace

OrbitController::OrbitController(const Camera& start, glm::dvec3 box_lo, glm::dvec3 box_hi) : camera_(start) {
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
  const double diagonal = std::max(glm::length(box_hi - box_lo), 1e-300);
  distances_ = {std::min(kNearest * diagonal, distance_), std::max(kFarthest * diagonal, distance_)};
  heights_ = {std::min(kNearest * diagonal, start.ortho_height), std::max(kFarthest * diagonal, start.ortho_height)};
  target_lo_ = glm::min(box_lo - diagonal, start.target);
  target_hi_ = glm::max(box_hi + diagonal, start.target);
}

void OrbitController::place_eye() {
  const glm::dvec3 around = std::cos(azimuth_) * reference_ + std::sin(azimuth_) * side_;
  camera_.eye = camera_.target + distance_ * (std::cos(elevation_) * around + std::sin(elevation_) * up_);
  camera_.up = up_;
}

void OrbitController::orbit(glm::dvec2 pixels) {
  // Dragging right turns the scene right, so the eye goes the other way round; dragging down tilts
  // the top of the scene towards the viewer. The azimuth stays within a turn, where sin and cos are
  // exact however far the drags add up.
  azimuth_ = std::remainder(azimuth_ - pixels.x * kRadiansPerPixel, 2.0 * std::numbers::pi);
  elevation_ = std::clamp(elevation_ + pixels.y * kRadiansPerPixel, -kMaxElevation, kMaxElevation);
  place_eye();
}

void OrbitController::zoom(double wheel_steps) {
  const double factor = std::pow(0.9, wheel_steps);
  if (camera_.projection == Projection::orthographic)
    camera_.ortho_height = std::clamp(camera_.ortho_height * factor, heights_.lo, heights_.hi);
  distance_ = std::clamp(distance_ * factor, distances_.lo, distances_.hi);
  place_eye();
}

void OrbitController::pan(glm::dvec2 pixels, int viewport_height) {
  const double world_per_pixel =
      (camera_.projection == Projection::orthographic ? camera_.ortho_height
                                                      : 2.0 * distance_ * std::tan(camera_.fov_y_deg * std::numbers::pi / 360.0)) /
      double(std::max(1, viewport_height));
  const glm::dvec3 forward = glm::normalize(camera_.target - camera_.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, up_));
  const glm::dvec3 screen_up = glm::cross(right, forward);
  // Screen y grows downwards; the scene follows the cursor, so the target moves against it.
  camera_.target += world_per_pixel * (-pixels.x * right + pixels.y * screen_up);
  camera_.target = glm::clamp(camera_.target, target_lo_, target_hi_);
  place_eye();
}

}  // namespace strata::viewer
