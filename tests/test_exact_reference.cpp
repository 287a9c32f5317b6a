// The exact reference: every answer checked against an independent one (a closed form, or a very
// fine midpoint integration of the same continuous model) within the bound it states, and that bound
// checked for being tight enough to mean something.
#include <atomic>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include <strata/core/errors.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/reference/exact_reference.hpp>
#include <strata/reference/reference_renderer.hpp>
#include "test_scenes.hpp"

namespace strata {
namespace {

using testing::chord_length;
using testing::compare;

// A float32 volume on [-extent/2, extent/2] with voxel (i, j, k) = value(i, j, k).
Volume float_volume(glm::ivec3 dims, double spacing, const std::function<double(int, int, int)>& value) {
  Volume volume;
  volume.dims = dims;
  volume.spacing = glm::dvec3(spacing);
  volume.type = VoxelType::float32;
  volume.data.resize(std::size_t(dims.x) * dims.y * dims.z * sizeof(float));
  float* voxels = reinterpret_cast<float*>(volume.data.data());
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) voxels[(std::size_t(k) * dims.y + j) * dims.x + i] = float(value(i, j, k));
  return volume;
}

// A field that varies along x only, voxel i holding values[i] (exact in float: the tests pick them so).
Volume x_field(const std::vector<double>& values, double spacing = 0.25) {
  return float_volume({int(values.size()), 3, 4}, spacing, [&](int i, int, int) { return values[i]; });
}

// The linear ramp 0.1, 0.2, .. 0.9 along x: the field most hard cases below cut with a sharp
// transfer function.
Volume x_ramp() {
  std::vector<double> values;
  for (int i = 0; i < 9; ++i) values.push_back(0.1 + 0.1 * i);
  return x_field(values);
}

// The integral of a piecewise-linear sigma(v) over v in [a, b] (a < b): trapezoids between control
// points, exact for a linear integrand.
double sigma_integral(const TransferFunction& tf, double a, double b) {
  std::vector<double> cuts{a};
  for (const ControlPoint& p : tf.points())
    if (p.value > a && p.value < b) cuts.push_back(p.value);
  cuts.push_back(b);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    sum += 0.5 * (cuts[i + 1] - cuts[i]) * (tf.evaluate(cuts[i]).w + tf.evaluate(cuts[i + 1]).w);
  return sum;
}

// Closed form of the optical depth along a ray through a field that varies along x only: between
// voxel centres v is linear in x, beyond the outer centres it is constant (clamp to edge).
double x_field_depth(const Volume& volume, const TransferFunction& tf, const Ray& ray) {
  double enter = 0.0, exit = 0.0;
  if (!shared::intersect_box(ray.origin, ray.direction, volume.box_lo(), volume.box_hi(), enter, exit)) return 0.0;
  double x0 = ray.origin.x + enter * ray.direction.x, x1 = ray.origin.x + exit * ray.direction.x;
  if (x0 > x1) std::swap(x0, x1);
  double per_x = (exit - enter) / std::max(x1 - x0, 1e-300);  // dt / dx
  if (ray.direction.x == 0.0)
    return tf.evaluate(sample_trilinear(volume, ray.origin + enter * ray.direction)).w * (exit - enter);
  std::vector<double> xs{x0};
  for (int i = 0; i < volume.dims.x; ++i) {
    double centre = volume.box_lo().x + (i + 0.5) * volume.spacing.x;
    if (centre > x0 && centre < x1) xs.push_back(centre);
  }
  xs.push_back(x1);
  glm::dvec3 p = ray.origin + enter * ray.direction;
  auto value_at = [&](double x) { return sample_trilinear(volume, glm::dvec3(x, p.y, p.z)); };
  double depth = 0.0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    double va = value_at(xs[i]), vb = value_at(xs[i + 1]), length = xs[i + 1] - xs[i];
    if (va == vb) depth += tf.evaluate(va).w * length;
    else depth += length / std::abs(vb - va) * sigma_integral(tf, std::min(va, vb), std::max(va, vb));
  }
  return depth * per_x;
}

// The continuous model by the midpoint rule with n samples, in double: sample_trilinear and the
// transfer function's own evaluate, nothing of the exact reference's.
glm::dvec4 midpoint(const Volume& volume, const TransferFunction& tf, const Ray& ray, int n) {
  double enter = 0.0, exit = 0.0;
  if (!shared::intersect_box(ray.origin, ray.direction, volume.box_lo(), volume.box_hi(), enter, exit)) return {};
  double h = (exit - enter) / n, depth = 0.0;
  glm::dvec3 radiance(0.0);
  for (int i = 0; i < n; ++i) {
    glm::dvec4 optics = tf.evaluate(sample_trilinear(volume, ray.origin + (enter + (i + 0.5) * h) * ray.direction));
    radiance += glm::dvec3(optics) * (std::exp(-depth) * -std::expm1(-optics.w * h));
    depth += optics.w * h;
  }
  return glm::dvec4(radiance, -std::expm1(-depth));
}

std::string sci(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

double max_channel(glm::dvec4 v) { return std::max({std::abs(v.r), std::abs(v.g), std::abs(v.b), std::abs(v.a)}); }

// The exact ray agrees with a midpoint integration of 2^20 samples within its bound plus the
// midpoint's own convergence, estimated from 2^19 samples (the midpoint error at least halves when
// the samples double, at kinks as well, so twice the change bounds what is left). Returns the ray.
ExactRay expect_matches_midpoint(const Volume& volume, const TransferFunction& tf, const Ray& ray, double slack = 0.0) {
  ExactRay exact = integrate_exact_ray(volume, tf, ray);
  glm::dvec4 fine = midpoint(volume, tf, ray, 1 << 20), coarse = midpoint(volume, tf, ray, 1 << 19);
  double convergence = 2.0 * max_channel(fine - coarse);
  EXPECT_LE(max_channel(exact.rgba - fine), exact.bound + convergence + slack)
      << "bound " << exact.bound << ", midpoint convergence " << convergence;
  return exact;
}

Ray ray_from(glm::dvec3 origin, glm::dvec3 direction) { return {origin, glm::normalize(direction)}; }
// The ray along `direction` through `point`, starting 5 units before it (outside the test volumes).
Ray ray_through(glm::dvec3 point, glm::dvec3 direction) {
  glm::dvec3 d = glm::normalize(direction);
  return {point - 5.0 * d, d};
}

TEST(ExactReference, SupportsTheLinearFilterUnshadedOnly) {
  RenderSettings settings;
  EXPECT_TRUE(exact_reference_supports(settings));
  settings.preintegration = true;
  settings.step = 3.0;
  EXPECT_TRUE(exact_reference_supports(settings));  // neither applies to the continuous model
  settings.shading = true;
  EXPECT_FALSE(exact_reference_supports(settings));
  settings.shading = false;
  settings.filter = Filter::cubic;
  EXPECT_FALSE(exact_reference_supports(settings));
}

TEST(ExactReference, HomogeneousBoxIsTheClosedFormWithinItsBound) {
  Scene scene = testing::constant_box_scene({0.9, 0.6, 0.3}, 1.3);
  scene.camera.eye = {2.7, -3.1, 1.9};
  Volume volume = make_volume(scene);
  for (bool inside : {false, true}) {
    if (inside) scene.camera.eye = {0.3, -0.2, 0.1}, scene.camera.fov_y_deg = 100.0;
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    ExactReference exact = render_exact_reference(volume, scene.transfer_function, rays, scene.width,
                                                  scene.height, scene.render);
    double worst_excess = -1.0;
    for (int y = 0; y < scene.height; ++y)
      for (int x = 0; x < scene.width; ++x) {
        Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
        double alpha = -std::expm1(-1.3 * chord_length(ray.origin, ray.direction, volume.box_lo(), volume.box_hi()));
        glm::dvec4 want(0.9 * alpha, 0.6 * alpha, 0.3 * alpha, alpha);
        double bound = exact.bound[std::size_t(y) * scene.width + x];
        // The chord's own rounding (long double against double) is below 1e-15.
        worst_excess = std::max(worst_excess, max_channel(glm::dvec4(exact.image.at(x, y)) - want) - bound - 1e-15);
      }
    EXPECT_LE(worst_excess, 0.0);
    EXPECT_LT(exact.stats.max_bound, 1e-7);
    EXPECT_GT(exact.stats.pieces, 0u);
  }
}

TEST(ExactReference, LinearRampWithLinearSigmaIsTheClosedForm) {
  // v from 0.1 to 0.9 along x, sigma = 2 + 6 v: sigma is linear in t between the clamp planes.
  Volume volume = x_ramp();
  TransferFunction tf({{0.0, glm::dvec3(0.7, 0.5, 0.2), 2.0}, {1.0, glm::dvec3(0.7, 0.5, 0.2), 8.0}});
  for (glm::dvec3 direction : {glm::dvec3(1, 0, 0), glm::dvec3(1, 0.13, -0.07), glm::dvec3(-1, 0.2, 0.3)}) {
    Ray ray = ray_through({0.02, 0.03, 0.05}, direction);
    ExactRay exact = integrate_exact_ray(volume, tf, ray);
    double alpha = -std::expm1(-x_field_depth(volume, tf, ray));
    glm::dvec4 want(0.7 * alpha, 0.5 * alpha, 0.2 * alpha, alpha);
    EXPECT_LE(max_channel(exact.rgba - want), exact.bound + 1e-14);
    EXPECT_LT(exact.bound, 1e-9);
    EXPECT_GT(alpha, 0.5);
  }
}

TEST(ExactReference, LinearRampWithVaryingColourMatchesAFineMidpoint) {
  Volume volume = x_ramp();
  TransferFunction tf({{0.0, glm::dvec3(0.0, 1.0, 0.2), 1.0}, {0.5, glm::dvec3(1.0, 0.2, 0.0), 3.0},
                       {1.0, glm::dvec3(0.3, 0.3, 1.0), 0.5}});
  ExactRay exact = expect_matches_midpoint(volume, tf, ray_through({0.0, 0.05, 0.1}, {1.0, 0.1, 0.02}));
  EXPECT_LT(exact.bound, 1e-8);
  EXPECT_GT(exact.panels, 0u);
}

// A transfer function that jumps from sigma 0 to 5 within 1e-6 of v, on a ramp field.
TEST(ExactReference, StepTransferFunctionIsTheClosedForm) {
  Volume volume = x_ramp();
  glm::dvec3 c(0.8, 0.6, 0.4);
  TransferFunction tf({{0.0, c, 0.0}, {0.43, c, 0.0}, {0.43 + 1e-6, c, 5.0}, {1.0, c, 5.0}});
  for (glm::dvec3 direction : {glm::dvec3(1, 0, 0), glm::dvec3(1, 0.11, 0.05), glm::dvec3(-1, -0.07, 0.2)}) {
    Ray ray = ray_through({0.01, 0.02, 0.04}, direction);
    ExactRay exact = integrate_exact_ray(volume, tf, ray);
    double alpha = -std::expm1(-x_field_depth(volume, tf, ray));
    EXPECT_LE(max_channel(exact.rgba - glm::dvec4(c * alpha, alpha)), exact.bound + 1e-14);
    EXPECT_LT(exact.bound, 1e-9);
  }
  // With the colour stepping too (black to white across the same 1e-6).
  TransferFunction coloured({{0.0, glm::dvec3(0.0), 0.0}, {0.43, glm::dvec3(0.0), 0.0},
                             {0.43 + 1e-6, glm::dvec3(1.0), 5.0}, {1.0, glm::dvec3(1.0), 5.0}});
  ExactRay exact = expect_matches_midpoint(volume, coloured, ray_through({0.0, 0.05, 0.1}, {1.0, 0.1, 0.02}));
  EXPECT_LT(exact.bound, 1e-8);
}

// Sigma 1e5 at one value only (a triangle 1e-6 wide): all of it lies between two lattice points.
TEST(ExactReference, SpikeTransferFunctionIsTheClosedForm) {
  Volume volume = x_ramp();
  glm::dvec3 c(0.2, 0.9, 0.5);
  TransferFunction tf({{0.0, c, 0.0}, {0.55 - 1e-6, c, 0.0}, {0.55, c, 1e5}, {0.55 + 1e-6, c, 0.0}, {1.0, c, 0.0}});
  Ray ray = ray_through({0.0, 0.05, 0.1}, {1.0, 0.1, 0.02});
  ExactRay exact = integrate_exact_ray(volume, tf, ray);
  double depth = x_field_depth(volume, tf, ray);
  double alpha = -std::expm1(-depth);
  EXPECT_GT(depth, 0.1);
  EXPECT_LE(max_channel(exact.rgba - glm::dvec4(c * alpha, alpha)), exact.bound + 1e-14);
  EXPECT_LT(exact.bound, 1e-9);
}

// Sigma from 0 to 1e3 within half a voxel's value range, colour ramping with it: a boundary layer
// a few thousandths of a voxel thick that the quadrature must resolve.
TEST(ExactReference, SteepRampInsideOneVoxelMatchesClosedFormAndMidpoint) {
  Volume volume = x_ramp();
  glm::dvec3 c(0.4, 0.7, 0.9);
  TransferFunction constant_colour({{0.0, c, 0.0}, {0.42, c, 0.0}, {0.47, c, 1e3}, {1.0, c, 1e3}});
  Ray ray = ray_through({0.0, 0.05, 0.1}, {1.0, 0.1, 0.02});
  ExactRay exact = integrate_exact_ray(volume, constant_colour, ray);
  double alpha = -std::expm1(-x_field_depth(volume, constant_colour, ray));
  EXPECT_LE(max_channel(exact.rgba - glm::dvec4(c * alpha, alpha)), exact.bound + 1e-14);
  TransferFunction ramp({{0.0, glm::dvec3(0.0), 0.0}, {0.42, glm::dvec3(0.0), 0.0},
                         {0.47, glm::dvec3(1.0, 0.5, 0.25), 1e3}, {1.0, glm::dvec3(1.0, 0.5, 0.25), 1e3}});
  exact = expect_matches_midpoint(volume, ramp, ray);
  EXPECT_LT(exact.bound, 1e-8);
  EXPECT_GT(exact.panels, 1u);
}

// Two voxels of the same value: v is constant across that cell, and exactly at a control value.
TEST(ExactReference, FieldConstantAcrossACellAtAControlValue) {
  Volume volume = x_field({0.25, 0.5, 0.5, 0.5, 0.75});
  TransferFunction tf({{0.0, glm::dvec3(0.1, 0.2, 0.9), 0.0}, {0.5, glm::dvec3(0.9, 0.5, 0.1), 4.0},
                       {1.0, glm::dvec3(0.5, 0.5, 0.5), 1.0}});
  Ray ray = ray_through({0.0, 0.02, -0.03}, {1.0, 0.05, 0.1});
  ExactRay exact = expect_matches_midpoint(volume, tf, ray);
  EXPECT_LT(exact.bound, 1e-8);
  TransferFunction grey({{0.0, glm::dvec3(0.6), 0.0}, {0.5, glm::dvec3(0.6), 4.0}, {1.0, glm::dvec3(0.6), 1.0}});
  exact = integrate_exact_ray(volume, grey, ray);
  double alpha = -std::expm1(-x_field_depth(volume, grey, ray));
  EXPECT_LE(max_channel(exact.rgba - glm::dvec4(glm::dvec3(0.6 * alpha), alpha)), exact.bound + 1e-14);
}

// Dense, empty, dense: the empty cells add nothing and the second slab is seen through the gap.
TEST(ExactReference, EmptyCellsBetweenTwoDenseOnes) {
  Volume volume = x_field({1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0});
  glm::dvec3 c(0.9, 0.3, 0.6);
  TransferFunction tf({{0.0, c, 0.0}, {0.3, c, 0.0}, {1.0, c, 2.0}});
  Ray ray = ray_through({0.0, 0.1, 0.0}, {1.0, 0.03, 0.02});
  ExactRay exact = integrate_exact_ray(volume, tf, ray);
  double alpha = -std::expm1(-x_field_depth(volume, tf, ray));
  EXPECT_LE(max_channel(exact.rgba - glm::dvec4(c * alpha, alpha)), exact.bound + 1e-14);
  TransferFunction coloured({{0.0, glm::dvec3(0.0), 0.0}, {0.3, glm::dvec3(0.0, 0.0, 1.0), 0.0}, {1.0, c, 2.0}});
  expect_matches_midpoint(volume, coloured, ray);
}

// A field varying along all three axes, and rays exactly on planes where the field's formula
// changes: a voxel-centre plane, the clamp plane, the box's face, and parallel to two axes.
TEST(ExactReference, RaysAlongPlanesAndFacesMatchAFineMidpoint) {
  double spacing = 0.25;
  Volume volume = float_volume({6, 5, 7}, spacing, [](int i, int j, int k) {
    return 0.5 + 0.4 * std::sin(0.9 * i + 0.3) * std::cos(1.1 * j - 0.2) * std::sin(0.7 * k + 0.5);
  });
  TransferFunction tf({{0.0, glm::dvec3(0.0, 0.2, 0.8), 0.0}, {0.45, glm::dvec3(0.2, 0.8, 0.3), 1.0},
                       {0.55, glm::dvec3(0.9, 0.4, 0.1), 6.0}, {1.0, glm::dvec3(1.0), 3.0}});
  glm::dvec3 lo = volume.box_lo();
  double centre_y1 = lo.y + 1.5 * spacing, clamp_z = lo.z + 0.5 * spacing;
  expect_matches_midpoint(volume, tf, ray_from({-2.0, centre_y1, 0.1}, {1.0, 0.0, 0.17}));  // on g_y = 1
  expect_matches_midpoint(volume, tf, ray_from({-2.0, 0.05, clamp_z}, {1.0, 0.21, 0.0}));   // on g_z = 0
  expect_matches_midpoint(volume, tf, ray_from({-2.0, lo.y, 0.1}, {1.0, 0.0, 0.1}));        // on the face
  expect_matches_midpoint(volume, tf, ray_from({0.13, -0.07, -3.0}, {0.0, 0.0, 1.0}));      // along z
  ExactRay corner = expect_matches_midpoint(volume, tf, ray_from(lo - 0.5, {1.0, 1.0, 1.0}));  // a diagonal
  EXPECT_LT(corner.bound, 1e-8);
  // Grazing: touching the box's edge only has no length inside, as the GPU's intersection says.
  // Along the box's edge: inside for the slab test (an origin on a face plane counts as inside).
  expect_matches_midpoint(volume, tf, ray_from({-2.0, lo.y, lo.z}, {1.0, 0.0, 0.0}));
  // Touching only a corner: no length inside, nothing gathered, nothing to bound.
  ExactRay corner_touch = integrate_exact_ray(volume, tf, ray_from(lo - glm::dvec3(1.0, 1.0, 0.0), {1.0, 1.0, -1.0}));
  EXPECT_EQ(corner_touch.rgba, glm::dvec4(0.0));
  EXPECT_EQ(corner_touch.pieces, 0u);
}

// Opaque media stop at a transmittance of 1e-12 with the rest in the bound.
TEST(ExactReference, TerminatesOpaqueRaysWithTheTailInItsBound) {
  Scene scene = testing::constant_box_scene({0.9, 0.6, 0.3}, 60.0);
  Volume volume = make_volume(scene);
  Ray ray = ray_from({0.1, -3.0, 0.2}, {0.0, 1.0, 0.0});
  ExactRay exact = integrate_exact_ray(volume, scene.transfer_function, ray);
  double alpha = -std::expm1(-120.0);
  EXPECT_LE(max_channel(exact.rgba - glm::dvec4(glm::dvec3(0.9, 0.6, 0.3) * alpha, alpha)), exact.bound);
  EXPECT_LT(exact.bound, 2e-12);
}

Scene step_marschner_lobb(double width) {
  Scene scene = testing::marschner_lobb_scene(32, 32);
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.0), 0.0}, {0.5, glm::dvec3(0.2, 0.3, 0.9), 0.0},
                                              {0.5 + width, glm::dvec3(1.0, 0.8, 0.3), 10.0},
                                              {1.0, glm::dvec3(1.0, 0.8, 0.3), 10.0}});
  scene.render.ert_transmittance = 0.0;
  return scene;
}

// On a smooth scene the converged point reference (1/8 voxel) and the exact one agree to the point
// reference's own error: the two integrate the same model.
TEST(ExactReference, AgreesWithTheConvergedPointReferenceOnMarschnerLobb) {
  Scene scene = testing::marschner_lobb_scene(32, 32);
  scene.render.ert_transmittance = 0.0;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  ExactReference exact = render_exact_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                                scene.render);
  Image point = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                 converged_settings(volume, scene.render));
  ImageDifference difference = compare(point, exact.image);
  RecordProperty("rmse", sci(difference.rmse));
  RecordProperty("max_abs", sci(difference.max_abs));
  RecordProperty("max_bound", sci(exact.stats.max_bound));
  // Measured: rmse 5.6e-5, max 1.0e-3 (the point reference's error at 1/8 voxel, from the TF's kinks).
  EXPECT_LT(difference.rmse, 2e-4);
  EXPECT_LT(exact.stats.max_bound, 1e-6);
  // And the point reference heads for the exact one: four times finer, several times closer.
  RenderSettings finer = converged_settings(volume, scene.render);
  finer.step /= 4.0;
  ImageDifference closer = compare(render_reference(volume, scene.transfer_function, rays, scene.width,
                                                    scene.height, finer), exact.image);
  RecordProperty("rmse_at_a_32nd_voxel", sci(closer.rmse));
  EXPECT_LT(closer.rmse, difference.rmse / 3.0);
}

// Every voxel type goes through the same value map as the point reference's.
TEST(ExactReference, EveryVoxelTypeAgreesWithThePointReference) {
  for (VoxelType type : all_voxel_types) {
    Scene scene = testing::marschner_lobb_scene(16, 16);
    scene.volume.type = type;
    scene.render.ert_transmittance = 0.0;
    Volume volume = make_volume(scene);
    CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    ExactReference exact = render_exact_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                                  scene.render);
    Image point = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                   converged_settings(volume, scene.render));
    EXPECT_LT(compare(point, exact.image).rmse, 2e-4) << to_string(type);
    EXPECT_LT(exact.stats.max_bound, 1e-6) << to_string(type);
  }
}

// A step transfer function: the point reference converges towards the exact one as its step
// shrinks (first order, the step's kink), so the exact one is the answer it is heading for.
TEST(ExactReference, PointReferenceConvergesTowardsItOnAStepTransferFunction) {
  Scene scene = step_marschner_lobb(1e-6);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  ExactReference exact = render_exact_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                                scene.render);
  EXPECT_LT(exact.stats.max_bound, 1e-6);
  double voxel = scene.spacing.x, previous = 1e30;
  std::vector<double> errors;
  for (double divisor : {4.0, 8.0, 16.0, 32.0}) {
    RenderSettings settings = scene.render;
    settings.step = voxel / divisor;
    Image point = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, settings);
    double rmse = compare(point, exact.image).rmse;
    errors.push_back(rmse);
    RecordProperty("rmse_voxel_over_" + std::to_string(int(divisor)), sci(rmse));
    EXPECT_LT(rmse, previous) << "step voxel / " << divisor;
    previous = rmse;
  }
  // Measured: about halving per halving of the step (first order at the step's crossing).
  EXPECT_LT(errors.back(), errors.front() / 4.0);
}

TEST(ExactReference, ReportsEveryRowAndStopsWhenCancelled) {
  Scene scene = testing::marschner_lobb_scene(16, 20);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  int last = 0;
  WorkControl control;
  control.progress = [&](const ProgressEvent& event) {
    EXPECT_STREQ(event.what, "exact reference rows");
    EXPECT_EQ(event.done, last + 1);
    last = event.done;
  };
  ExactReference whole = render_exact_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                                scene.render, {}, control);
  EXPECT_EQ(last, scene.height);
  std::atomic<bool> cancel = false;
  control.cancel = &cancel;
  control.progress = [&](const ProgressEvent& event) {
    if (event.done == 3) cancel = true;
  };
  EXPECT_THROW(render_exact_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render,
                                      {}, control),
               Cancelled);
  RenderSettings shaded = scene.render;
  shaded.shading = true;
  EXPECT_THROW(render_exact_reference(volume, scene.transfer_function, rays, scene.width, scene.height, shaded),
               std::invalid_argument);
}

}  // namespace
}  // namespace strata
