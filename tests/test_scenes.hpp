#pragma once
// Small scenes built in code for tests, and image comparisons.
#include <algorithm>
#include <cmath>

#include <strata/core/image.hpp>
#include <strata/core/image_difference.hpp>
#include <strata/core/scene.hpp>

namespace strata::testing {

// A box of constant value 0.5 spanning [-1, 1]^3 whose transfer function is the constant (color,
// sigma): every ray's exact answer is color (1 - exp(-sigma L)) with L its chord through the box.
inline Scene constant_box_scene(glm::dvec3 color, double sigma, int dims = 16) {
  Scene scene;
  scene.volume.generator = Generator::constant;
  scene.volume.dims = glm::ivec3(dims);
  scene.volume.value = 0.5;
  scene.spacing = glm::dvec3(2.0 / dims);
  scene.transfer_function = TransferFunction({{0.0, color, sigma}, {1.0, color, sigma}});
  scene.width = scene.height = 48;
  scene.render.ert_transmittance = 0.0;
  return scene;
}

// Blobs moving over `steps` time steps: each step differs from the others, so a stale or torn step
// shows.
inline Scene blobs_scene(int steps, glm::ivec3 dims = {40, 36, 32}) {
  Scene scene;
  scene.volume.generator = Generator::blobs;
  scene.volume.dims = dims;
  scene.volume.steps = steps;
  scene.spacing = glm::dvec3(2.0 / dims.x);
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.0), 0.0},
                                              {0.15, glm::dvec3(0.2, 0.4, 1.0), 0.0},
                                              {1.0, glm::dvec3(1.0, 0.9, 0.6), 14.0}});
  scene.camera.eye = {3.2, -2.4, 2.0};
  scene.width = 40;
  scene.height = 32;
  scene.render.step = 0.5 * scene.spacing.x;
  scene.render.ert_transmittance = 0.0;
  return scene;
}

// Marschner-Lobb on [-1, 1]^3 with a ramp transfer function much like ../shared/scenes/ml256.json.
inline Scene marschner_lobb_scene(int dims, int image_size) {
  Scene scene;
  scene.volume.generator = Generator::marschner_lobb;
  scene.volume.dims = glm::ivec3(dims);
  scene.spacing = glm::dvec3(2.0 / dims);
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.0), 0.0},
                                              {0.3, glm::dvec3(0.3, 0.2, 0.1), 0.0},
                                              {0.6, glm::dvec3(0.9, 0.5, 0.2), 12.0},
                                              {1.0, glm::dvec3(1.0, 0.95, 0.8), 40.0}});
  scene.camera.eye = {3.9, 2.25, 2.6};
  scene.camera.target = {0, 0, 0};
  scene.camera.up = {0, 0, 1};
  scene.camera.fov_y_deg = 35.0;
  scene.width = scene.height = image_size;
  scene.render.step = 0.5 * 2.0 / dims;
  return scene;
}

// Every image comparison in the tests goes through image_difference.hpp: a NaN or Inf makes max_abs
// and rmse NaN, so neither EXPECT_LT nor EXPECT_GT on them passes a garbage image.
using strata::ImageDifference;
inline ImageDifference compare(const Image& a, const Image& b) { return image_difference(a, b); }

// The largest difference of every pixel of `image` from `expected(x, y)` (premultiplied RGBA, double),
// NaN when a pixel is not finite.
template <class Expected>
double max_abs_error(const Image& image, Expected expected) {
  DifferenceSum sum;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      glm::dvec4 want = expected(x, y);
      for (int c = 0; c < 4; ++c) sum.add(double(image.at(x, y)[c]), want[c]);
    }
  return sum.max_abs();
}

// The chord of a ray through [lo, hi], computed apart from the renderer's own intersection code.
inline double chord_length(glm::dvec3 o, glm::dvec3 d, glm::dvec3 lo, glm::dvec3 hi) {
  long double enter = 0.0L, exit = 1e300L;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return 0.0;
      continue;
    }
    long double t1 = (lo[a] - (long double)o[a]) / d[a], t2 = (hi[a] - (long double)o[a]) / d[a];
    enter = std::max(enter, std::min(t1, t2));
    exit = std::min(exit, std::max(t1, t2));
  }
  return exit > enter ? double(exit - enter) : 0.0;
}

}  // namespace strata::testing
