#pragma once
// The transfer function: a normalized scalar v in [0, 1] maps to an emission colour (linear RGB) and an
// extinction coefficient sigma per world unit, piecewise linear between control points.
#include <cstddef>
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

struct ControlPoint {
  double value = 0.0;       // v, strictly increasing across points
  glm::dvec3 color{0.0};    // emission, linear RGB, each >= 0
  double sigma = 0.0;       // extinction per world unit, >= 0
};

class TransferFunction {
 public:
  // Throws TransferFunctionError (a std::invalid_argument) if points are empty, values are not
  // strictly increasing or outside [0, 1], or a colour or sigma is negative or not finite.
  explicit TransferFunction(std::vector<ControlPoint> points);

  // (r, g, b, sigma) at v; constant beyond the first and last points (clamp, as the GPU table does).
  glm::dvec4 evaluate(double v) const;
  // The GPU table: n texels, texel i holds evaluate(i / (n - 1)). Throws std::invalid_argument if n < 2.
  std::vector<glm::vec4> table(int n) const;
  const std::vector<ControlPoint>& points() const { return points_; }
  double max_sigma() const;

 private:
  std::vector<ControlPoint> points_;
};

}  // namespace strata
