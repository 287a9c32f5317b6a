#pragma once
// The exact reference's arithmetic on one smooth piece of a ray (exact_reference.hpp): the value
// cubic, its crossings of the transfer function's control values, and the transfer function as
// linear pieces in v. Internal to strata_reference; the tests reach it through exact_reference.hpp.
#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/transfer_function.hpp"

namespace strata::exact {

// c[0] + c[1] s + c[2] s^2 + c[3] s^3.
struct Cubic {
  std::array<double, 4> c{0.0, 0.0, 0.0, 0.0};
  double operator()(double s) const { return ((c[3] * s + c[2]) * s + c[1]) * s + c[0]; }
  double derivative(double s) const { return (3.0 * c[3] * s + 2.0 * c[2]) * s + c[1]; }
  double second_derivative(double s) const { return 6.0 * c[3] * s + 2.0 * c[2]; }
  // The same polynomial in u = s - a: a Taylor shift, so a sub-piece's values are computed from
  // its own start, where they are small, and not as differences of the piece's.
  Cubic shifted(double a) const { return {{(*this)(a), derivative(a), 0.5 * second_derivative(a), c[3]}}; }
  // Integral from 0 to s.
  double integral(double s) const { return (((0.25 * c[3] * s + c[2] / 3.0) * s + 0.5 * c[1]) * s + c[0]) * s; }
};

// x + (y - x) * (alpha + beta s): one trilinear lerp along an axis, raising the degree by one.
Cubic lerp(const Cubic& x, const Cubic& y, double alpha, double beta);

// The points in (0, length) where `p` changes direction, sorted: at most two.
int turning_points(const Cubic& p, double length, double out[2]);

// The s in [a, b] with p(s) = value, where p is monotone on [a, b] and value lies strictly between
// p(a) and p(b): bracketed Newton, bisecting whenever Newton leaves the bracket, to the last bit.
double crossing(const Cubic& p, double value, double a, double b);

// The transfer function on one interval of v: sigma(v) = sigma + sigma_slope * (v - v0), and the
// colour likewise. Beyond the end points both slopes are 0.
struct TfPiece {
  double v0 = 0.0, sigma = 0.0, sigma_slope = 0.0;
  glm::dvec3 color{0.0}, color_slope{0.0};
};

// The transfer function as linear pieces, and the values where it has a kink (its control values,
// and 0 and 1 where a value's clamp would be).
class TfPieces {
 public:
  explicit TfPieces(const TransferFunction& tf);
  const TfPiece& at(double v) const;  // the piece that holds v (either one at a control value)
  const std::vector<double>& breaks() const { return breaks_; }
  double max_color() const { return max_color_; }  // the largest colour channel anywhere

 private:
  std::vector<double> values_;   // control values
  std::vector<TfPiece> pieces_;  // values_.size() + 1: below the first, between, above the last
  std::vector<double> breaks_;   // sorted, unique
  double max_color_ = 0.0;
};

}  // namespace strata::exact
