#pragma once
// The pre-integrated transfer function: for a segment along which the scalar runs linearly from
// `front` to `back`, the average extinction over the segment and the extinction-weighted average
// emission. The optical depth of a segment of length L is then exactly L * average sigma (the depth
// is linear in L); the colour neglects attenuation inside the segment (docs/optics.md). Both are
// integrated in closed form in double precision: sigma and colour are piecewise linear, so on each
// piece between control points sigma is a trapezoid and colour * sigma a quadratic, which Simpson's
// rule integrates exactly. Values are clamped to [0, 1] first, as the GPU's table is.
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/transfer_function.hpp"

namespace strata {

// Texels per axis of the GPU's 2D table (512^2 RGBA32F, 4 MiB), interpolated bilinearly.
inline constexpr int kPreintegrationTableSize = 1024;

// (average colour rgb, average sigma) over the values between front and back, in either order.
glm::dvec4 preintegrated(const TransferFunction& tf, double front, double back);

// n x n texels, x the front value i / (n - 1), y the back value: preintegrated() rounded to float.
std::vector<glm::vec4> preintegration_table(const TransferFunction& tf, int n = kPreintegrationTableSize);

}  // namespace strata
