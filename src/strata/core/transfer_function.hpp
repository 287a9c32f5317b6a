#pragma once
// The transfer function: a normalized scalar v in [0, 1] maps to an emission colour (linear RGB) and an
// extinction coefficient sigma per world unit, piecewise linear between control points.
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace strata {

// What TransferFunction's constructor throws: which control point is bad and why, so a scene parser
// can name the point's key path. what() is "transfer function point <i>: <reason>".
class TransferFunctionError : public std::invalid_argument {
 public:
  static constexpr std::size_t no_point = static_cast<std::size_t>(-1);  // e.g. the list is empty
  TransferFunctionError(std::size_t point, const std::string& reason);
  std::size_t point() const { return point_; }
  const std::string& reason() const { return reason_; }

 private:
  std::size_t point_;
  std::string reason_;
};

// What the renderer can hold, checked once here for every transfer function (scene, viewer, tests).
// The GPU's table is float, and the optical model (shaders/optics.h) saturates at any sigma a float
// holds, so that is the bound on sigma. A ray's radiance is a sum of emission times weights that sum
// to at most 1, and shading multiplies a colour by at most ambient + diffuse and adds specular (each
// at most 1e3, docs/scene.md): colours up to 1e30 keep every emission, table entry and radiance far
// inside float, with room for the sums' rounding.
inline constexpr double kMaxSigma = std::numeric_limits<float>::max();
inline constexpr double kMaxColor = 1e30;
// The largest sigma a GPU table texel holds: interpolating two texels (the shader's mix, the
// sampler's filter) may round past the largest float when both lie at it, and an infinite sigma times
// a zero length is NaN. Anything above 1e38 is opaque in every segment longer than 1e-36 anyway.
inline constexpr double kMaxTableSigma = 1e38;

// A GPU table's texel (colour, sigma) in float, sigma at most kMaxTableSigma. For every table the
// shader reads: the transfer function's and the pre-integrated one.
glm::vec4 table_texel(glm::dvec4 optical);

struct ControlPoint {
  double value = 0.0;       // v, strictly increasing across points
  glm::dvec3 color{0.0};    // emission, linear RGB, each in [0, kMaxColor]
  double sigma = 0.0;       // extinction per world unit, in [0, kMaxSigma]
};

class TransferFunction {
 public:
  // Throws TransferFunctionError (a std::invalid_argument) if points are empty, values are not
  // strictly increasing or outside [0, 1], or a colour or sigma is negative, not finite or above
  // kMaxColor or kMaxSigma.
  explicit TransferFunction(std::vector<ControlPoint> points);

  // (r, g, b, sigma) at v; constant beyond the first and last points (clamp, as the GPU table does).
  glm::dvec4 evaluate(double v) const;
  // The GPU table: n texels, texel i holds table_texel(evaluate(i / (n - 1))). Throws
  // std::invalid_argument if n < 2.
  std::vector<glm::vec4> table(int n) const;
  const std::vector<ControlPoint>& points() const { return points_; }
  double max_sigma() const;

 private:
  std::vector<ControlPoint> points_;
};

// The largest sigma of `tf` over normalized values in [min(lo, hi), max(lo, hi)]. Exact: sigma is
// piecewise linear (constant beyond the first and last points), so the maximum lies at an end of the
// interval or at a control point inside it. lo may be -infinity and hi +infinity.
double max_sigma_in(const TransferFunction& tf, double lo, double hi);

}  // namespace strata
