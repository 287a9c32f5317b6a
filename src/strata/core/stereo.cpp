#include "strata/core/stereo.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace strata {

StereoPair stereo_pair(const Camera& camera, int width, int height, const StereoSettings& settings) {
  if (camera.projection != Projection::perspective)
    throw std::invalid_argument("stereo: needs a perspective camera");
  double convergence = settings.convergence.value_or(glm::length(camera.target - camera.eye));
  double separation = settings.eye_separation.value_or(convergence * kDefaultSeparationRatio);
  if (!(convergence > 0.0)) throw std::invalid_argument("stereo.convergence: must be > 0");
  if (!(separation >= 0.0)) throw std::invalid_argument("stereo.eye_separation: must be >= 0");
  CameraRays centre = camera_rays(camera, width, height);
  glm::dvec3 right = glm::normalize(centre.direction_du);
  double half = 0.5 * separation;
  // Each eye moves by -+half along right and its frustum shears by +-half / convergence, so both see
  // the point centre.origin + convergence * (direction + u du + v dv) through the same pixel (u, v).
  StereoPair pair;
  pair.left = pair.right = centre;
  pair.left.origin = pair.left_eye = centre.origin - half * right;
  pair.right.origin = pair.right_eye = centre.origin + half * right;
  pair.left.direction = centre.direction + (half / convergence) * right;
  pair.right.direction = centre.direction - (half / convergence) * right;
  pair.eye_separation = separation;
  pair.convergence = convergence;
  return pair;
}

double disparity_pixels(const Camera& camera, int width, int height, double eye_separation, double convergence,
                        double depth) {
  double half_width = std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180.0) * double(width) / double(height);
  return eye_separation * double(width) * (1.0 / convergence - 1.0 / depth) / (2.0 * half_width);
}

StereoMode parse_stereo_mode(const std::string& text) {
  if (text == "mono") return StereoMode::mono;
  if (text == "separate") return StereoMode::separate;
  if (text == "side-by-side") return StereoMode::side_by_side;
  if (text == "top-bottom") return StereoMode::top_bottom;
  if (text == "anaglyph") return StereoMode::anaglyph;
  if (text == "multiview") return StereoMode::multiview;
  throw std::invalid_argument("unknown stereo mode '" + text +
                              "' (mono, separate, side-by-side, top-bottom, anaglyph, multiview)");
}

std::string to_string(StereoMode mode) {
  switch (mode) {
    case StereoMode::mono: return "mono";
    case StereoMode::separate: return "separate";
    case StereoMode::side_by_side: return "side-by-side";
    case StereoMode::top_bottom: return "top-bottom";
    case StereoMode::anaglyph: return "anaglyph";
    case StereoMode::multiview: return "multiview";
  }
  return "mono";
}

}  // namespace strata
