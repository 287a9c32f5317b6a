#pragma once
// Error bounds and estimates a render reports about itself (`strata render --stats`): the early
// termination bound and the step-size error estimated from a half-step render of a tile. Header-only
// arithmetic, shared by apps/ and the tests. docs/optics.md and docs/accuracy.md derive both.
#include <algorithm>
#include <cmath>

#include "strata/core/image.hpp"
#include "strata/core/image_difference.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/core/transfer_function.hpp"

namespace strata {

// The largest emission colour channel of the transfer function: it is piecewise linear, so the
// maximum is at a control point.
inline double max_emission(const TransferFunction& tf) {
  double largest = 0.0;
  for (const ControlPoint& p : tf.points()) largest = std::max({largest, p.color.r, p.color.g, p.color.b});
  return largest;
}

// What early termination at transmittance `ert_transmittance` can change, per channel: a ray stops
// only with T < T_ert, and what lies behind adds at most T * max_c to colour and T to alpha. With
// several bricks each one stops on its own opacity; the later bricks' tails are weighted by the
// transmittance in front of them (< T_ert once one stopped), so the sum is a geometric series:
// T / (1 - T) instead of T. 0 when termination is off.
inline double ert_error_bound(const TransferFunction& tf, double ert_transmittance, int bricks = 1) {
  if (ert_transmittance <= 0.0) return 0.0;
  double t = bricks > 1 ? ert_transmittance / (1.0 - ert_transmittance) : ert_transmittance;
  return t * std::max(1.0, max_emission(tf));
}

// The lattice's midpoint rule converges as step^2 on smooth data (docs/optics.md): I_h - I = C h^2 +
// O(h^3), so I_h - I_{h/2} = C h^2 (1 - 2^-2) and the error of the step-h image is that difference
// times 1 / (1 - 2^-order) = 4/3 (Richardson).
inline constexpr int kStepErrorOrder = 2;

struct StepErrorEstimate {
  Rect tile;            // the pixels both renders took
  double rmse = 0.0;    // estimated error of the step-h render over the tile, linear RGBA
  double max_abs = 0.0;
};

// The centred tile of at most size x size pixels where both renders are compared.
inline Rect centred_tile(int width, int height, int size = 64) {
  int w = std::min(width, size), h = std::min(height, size);
  return {(width - w) / 2, (height - h) / 2, w, h};
}

// `full` is the step-h image; `half_step` the same pixels (its rect) rendered at h / 2.
inline StepErrorEstimate estimate_step_error(const Image& full, const PartialImage& half_step,
                                             int order = kStepErrorOrder) {
  const double factor = 1.0 / (1.0 - std::pow(2.0, -order));
  StepErrorEstimate estimate{half_step.rect};
  DifferenceSum sum;  // a NaN in either render makes the estimate NaN, not 0
  for (int y = half_step.rect.y; y < half_step.rect.y + half_step.rect.height; ++y)
    for (int x = half_step.rect.x; x < half_step.rect.x + half_step.rect.width; ++x)
      for (int c = 0; c < 4; ++c) sum.add(factor * (double(full.at(x, y)[c]) - double(half_step.at(x, y)[c])));
  estimate.rmse = sum.rmse();
  estimate.max_abs = sum.max_abs();
  return estimate;
}

}  // namespace strata
