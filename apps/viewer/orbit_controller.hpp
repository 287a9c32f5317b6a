#pragma once
// Turns mouse drags into camera moves: orbit about the target (azimuth about the camera's up vector,
// elevation kept short of the poles, where the view would flip), zoom along the view axis, and pan
// that moves the target with the cursor. Every move keeps the camera valid for camera_rays and within
// reach of the volume: however long a drag or a wheel turns, the eye never reaches the target or
// runs off to where no step the renderer accepts could see the volume.
#include <glm/glm.hpp>

#include <strata/core/camera.hpp>

namespace strata::viewer {

class OrbitController {
 public:
  // `box_lo`, `box_hi`: the volume's world box, which sets the limits of zoom and pan (a thousandth
  // to a thousand times its diagonal; the target within one diagonal of it), widened to take in the
  // start camera. Throws std::invalid_argument when the eye is on the target or looks along up.
  OrbitController(const Camera& start, glm::dvec3 box_lo, glm::dvec3 box_hi);

  void orbit(glm::dvec2 pixels);  // a left drag: 0.25 degrees per pixel
  void zoom(double wheel_steps);  // each step 10% nearer (or a 10% smaller orthographic height)
  // A right or middle drag: the point under the cursor on the target's plane follows the cursor.
  void pan(glm::dvec2 pixels, int viewport_height);
  const Camera& camera() const { return camera_; }

 private:
  struct Range {
    double lo, hi;
  };
  void place_eye();

  Camera camera_;
  glm::dvec3 up_, reference_, side_;  // orthonormal: azimuth 0 looks from the reference direction
  double azimuth_ = 0.0, elevation_ = 0.0, distance_ = 1.0;  // radians, world units
  Range distances_{}, heights_{};     // of the eye from the target; of an orthographic image
  glm::dvec3 target_lo_{0.0}, target_hi_{0.0};
};

}  // namespace strata::viewer
