#pragma once
// Cameras and the per-pixel rays they make, in world units.
#include <string>

#include <glm/glm.hpp>

#include "strata/shaders/rays.h"

namespace strata {

enum class Projection { perspective, orthographic };

struct Camera {
  Projection projection = Projection::perspective;
  glm::dvec3 eye{0.0, -3.0, 0.0};
  glm::dvec3 target{0.0};
  glm::dvec3 up{0.0, 0.0, 1.0};
  double fov_y_deg = 35.0;      // perspective
  double ortho_height = 2.0;    // orthographic: the image's height in world units
};

// The six vectors of rays.h for one camera and image size. right = forward x up, so looking along +y
// with up +z, +x is to the right.
struct CameraRays {
  glm::dvec3 origin, origin_du, origin_dv;
  glm::dvec3 direction, direction_du, direction_dv;
};

// What makes `camera` unusable, or empty: eye == target, a zero up, up (nearly) parallel to the view
// direction, a field of view outside (0, 180) degrees or a height that is not > 0. The text starts with
// the scene key: "camera.up: must not be the zero vector", "camera: up is parallel ...".
std::string camera_problem(const Camera& camera);

// Throws std::invalid_argument with camera_problem's text for a camera it objects to.
CameraRays camera_rays(const Camera& camera, int width, int height);

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
};

// The ray through the centre of pixel (x, y), row 0 at the top: the same formula the shader uses.
Ray pixel_ray(const CameraRays& rays, int x, int y, int width, int height);

}  // namespace strata
