#pragma once
// Turns mouse drags into camera moves: orbit about the target (azimuth about the camera's up vector,
// elevation kept short of the poles, where the view would flip), zoom along the view axis, and pan
// that moves the target with the cursor.
#include <glm/glm.hpp>

#include "camera.hpp"

namespace strata::viewer {

class OrbitController {
 public:
  // Throws std::invalid_argument when the eye is on the target or looks along the up vector.
  explicit OrbitController(const Camera& start);

  void orbit(glm::dvec2 pixels);  // a left drag: 0.25 degrees per pixel
  void zoom(double wheel_steps);  // each step 10% nearer (or a 10% smaller orthographic height)
  // A right or middle drag: the point under the cursor on the target's plane follows the cursor.
  void pan(glm::dvec2 pixels, int viewport_height);
  const Camera& camera() const { return camera_; }

 private:
  void place_eye();

  Camera camera_;
  glm::dvec3 up_, reference_, side_;  // orthonormal: azimuth 0 looks from the reference direction
  double azimuth_ = 0.0, elevation_ = 0.0, distance_ = 1.0;  // radians, world units
};

}  // namespace strata::viewer
