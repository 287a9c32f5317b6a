#pragma once
// Off-axis stereo: two eyes side by side along the camera's right vector, with parallel view axes and
// asymmetric frusta that meet on the convergence plane (zero parallax there). Never toe-in, which
// rotates the eyes towards each other and adds vertical parallax at the image's corners.
#include <optional>
#include <string>

#include "strata/core/camera.hpp"

namespace strata {

enum class StereoMode { mono, separate, side_by_side, top_bottom, anaglyph, multiview };

struct StereoSettings {
  StereoMode mode = StereoMode::mono;
  std::optional<double> eye_separation;  // world units; default convergence / 30
  std::optional<double> convergence;     // distance to the zero-parallax plane; default |target - eye|
};

struct StereoPair {
  CameraRays left, right;
  glm::dvec3 left_eye, right_eye;  // where each eye's rays start (for visibility order)
  double eye_separation = 0.0;
  double convergence = 0.0;
};

// The 1/30 rule: a separation of a thirtieth of the distance to the zero-parallax plane keeps the
// nearest and farthest parts of a scene about that deep within comfortable parallax.
inline constexpr double kDefaultSeparationRatio = 1.0 / 30.0;

// Throws std::invalid_argument for an orthographic camera (no parallax without an eye point), a
// negative separation or a non-positive convergence.
StereoPair stereo_pair(const Camera& camera, int width, int height, const StereoSettings& settings);

// The horizontal disparity x_right - x_left, in pixels, of a point at distance `depth` along the view
// axis: eye_separation * width * (1/convergence - 1/depth) / (2 tan(fov/2) aspect). Zero on the
// convergence plane, negative (crossed) nearer, positive (uncrossed) farther.
double disparity_pixels(const Camera& camera, int width, int height, double eye_separation, double convergence,
                        double depth);

StereoMode parse_stereo_mode(const std::string& text);  // throws std::invalid_argument
std::string to_string(StereoMode mode);

}  // namespace strata
