#include "strata/reference/exact_pieces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace strata::exact {

Cubic lerp(const Cubic& x, const Cubic& y, double alpha, double beta) {
  Cubic out;
  for (int k = 0; k < 4; ++k) {
    double difference = y.c[k] - x.c[k];
    out.c[k] += x.c[k] + difference * alpha;
    if (k < 3) out.c[k + 1] += difference * beta;  // the degree never passes 3: three lerps of constants
  }
  return out;
}

int turning_points(const Cubic& p, double length, double out[2]) {
  // p'(s) = A s^2 + B s + C, solved without cancellation (the root of larger magnitude first).
  double A = 3.0 * p.c[3], B = 2.0 * p.c[2], C = p.c[1];
  double roots[2];
  int n = 0;
  if (A == 0.0) {
    if (B != 0.0) roots[n++] = -C / B;
  } else {
    double discriminant = B * B - 4.0 * A * C;
    if (discriminant > 0.0) {
      double q = -0.5 * (B + std::copysign(std::sqrt(discriminant), B));
      roots[n++] = q / A;
      if (q != 0.0) roots[n++] = C / q;
    }
  }
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    double s = roots[i];
    // Two Newton steps on p' polish what the formula's rounding left.
    for (int k = 0; k < 2; ++k) {
      double curvature = p.second_derivative(s);
      if (curvature != 0.0) s -= p.derivative(s) / curvature;
    }
    if (std::isfinite(s) && s > 0.0 && s < length) out[kept++] = s;
  }
  if (kept == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
  if (kept == 2 && out[0] == out[1]) kept = 1;
  return kept;
}

double crossing(const Cubic& p, double value, double a, double b) {
  double fa = p(a) - value, fb = p(b) - value;
  bool rising = fb > fa;
  double lo = a, hi = b;
  // Start where the chord crosses: exact for a linear piece, the common case.
  double x = a + (b - a) * (fa / (fa - fb));
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 200; ++iteration) {
    double f = p(x) - value;
    if (f == 0.0) return x;
    if ((f < 0.0) == rising) lo = x; else hi = x;
    double slope = p.derivative(x);
    double next = slope != 0.0 ? x - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == x || next <= lo || next >= hi) return x;  // no double lies between: converged
    x = next;
  }
  return x;
}

TfPieces::TfPieces(const TransferFunction& tf) {
  const std::vector<ControlPoint>& points = tf.points();
  for (const ControlPoint& point : points) {
    values_.push_back(point.value);
    max_color_ = std::max({max_color_, point.color.r, point.color.g, point.color.b});
  }
  pieces_.push_back({points.front().value, points.front().sigma, 0.0, points.front().color, glm::dvec3(0.0)});
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const ControlPoint &p = points[i], &q = points[i + 1];
    double width = q.value - p.value;
    pieces_.push_back({p.value, p.sigma, (q.sigma - p.sigma) / width, p.color, (q.color - p.color) / width});
  }
  pieces_.push_back({points.back().value, points.back().sigma, 0.0, points.back().color, glm::dvec3(0.0)});
  breaks_ = values_;
  breaks_.push_back(0.0);
  breaks_.push_back(1.0);
  std::sort(breaks_.begin(), breaks_.end());
  breaks_.erase(std::unique(breaks_.begin(), breaks_.end()), breaks_.end());
}

const TfPiece& TfPieces::at(double v) const {
  // Piece k + 1 starts at values_[k]; values below the first point take piece 0.
  std::size_t k = std::size_t(std::upper_bound(values_.begin(), values_.end(), v) - values_.begin());
  return pieces_[std::min(k, pieces_.size() - 1)];
}

}  // namespace strata::exact
