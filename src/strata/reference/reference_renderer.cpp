#include "strata/reference/reference_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "strata/shaders/optics.h"
#include "strata/core/preintegration.hpp"
#include "strata/shaders/shading.h"
#include "strata/shaders/rays.h"
#include "strata/core/errors.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/sample_levels.hpp"

namespace strata {
namespace {

// Fetches normalized voxel values without converting the whole volume to double first.
template <class T>
struct VoxelGrid {
  const T* data;
  glm::ivec3 dims;
  double scale, offset;

  double at(int x, int y, int z) const {
    std::size_t index = (std::size_t(z) * std::size_t(dims.y) + std::size_t(y)) * std::size_t(dims.x) + std::size_t(x);
    return double(data[index]) * scale + offset;
  }

  // g is in voxel-centre coordinates (voxel i has its centre at g = i).
  double trilinear(glm::dvec3 g) const {
    int i[3], j[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      double c = std::clamp(g[a], 0.0, double(dims[a] - 1));
      i[a] = std::min(int(c), std::max(dims[a] - 2, 0));
      j[a] = std::min(i[a] + 1, dims[a] - 1);
      f[a] = c - i[a];
    }
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    double c00 = lerp(at(i[0], i[1], i[2]), at(j[0], i[1], i[2]), f[0]);
    double c10 = lerp(at(i[0], j[1], i[2]), at(j[0], j[1], i[2]), f[0]);
    double c01 = lerp(at(i[0], i[1], j[2]), at(j[0], i[1], j[2]), f[0]);
    double c11 = lerp(at(i[0], j[1], j[2]), at(j[0], j[1], j[2]), f[0]);
    return lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2]);
  }

  // The cubic B-spline over the 4^3 voxels around g, indices clamped to the volume (what
  // clamp-to-edge gives the GPU's eight linear fetches).
  double tricubic(glm::dvec3 g) const {
    int first[3];
    double w[3][4];
    for (int a = 0; a < 3; ++a) {
      double i = std::floor(g[a]), f = g[a] - i;
      first[a] = int(i) - 1;
      w[a][0] = (1.0 - f) * (1.0 - f) * (1.0 - f) / 6.0;
      w[a][1] = (4.0 - 6.0 * f * f + 3.0 * f * f * f) / 6.0;
      w[a][2] = (1.0 + 3.0 * f + 3.0 * f * f - 3.0 * f * f * f) / 6.0;
      w[a][3] = f * f * f / 6.0;
    }
    auto index = [&](int a, int k) { return std::clamp(first[a] + k, 0, dims[a] - 1); };
    double sum = 0.0;
    for (int z = 0; z < 4; ++z)
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
          sum += w[0][x] * w[1][y] * w[2][z] * at(index(0, x), index(1, y), index(2, z));
    return sum;
  }

  double filtered(glm::dvec3 g, Filter filter) const { return filter == Filter::cubic ? tricubic(g) : trilinear(g); }
};

template <class T>
VoxelGrid<T> grid_of(const Volume& volume) {
  const ValueMap map = volume.value_map();
  return {reinterpret_cast<const T*>(volume.voxels().data()), volume.dims, map.scale, map.offset};
}

template <class T>
struct RayMarcher {
  VoxelGrid<T> grid;
  const TransferFunction& tf;
  glm::dvec3 lo, hi, spacing;
  double step, stop_depth;
  int max_samples;
  bool shading;
  glm::dvec4 lighting;
  glm::dvec3 gradient_scale;  // shading_gradient_scale: texel differences to the gradient shading.h takes
  bool preintegration;
  Filter filter;
  const Clipping* clip = nullptr;  // render.crop and render.clip (core/clipping.hpp)
  // Adaptive sampling: the global level grid (null: off), its map, and the level rule's floats, as
  // the shader has them (optics.h adaptive_level).
  const SampleLevelGrid* levels = nullptr;
  glm::dvec3 level_scale{0.0};
  float level_step = 0.0f, level_max = 0.0f, level_tolerance = 0.0f;

  glm::ivec3 level_cell(const Ray& ray, double t) const {
    glm::dvec3 c = glm::floor((ray.origin + t * ray.direction - lo) * level_scale);
    return glm::ivec3(glm::clamp(c, glm::dvec3(0.0), glm::dvec3(levels->cells - 1)));
  }
  double level_of(glm::ivec3 cell) const {
    glm::vec2 r = levels->at(cell);
    return double(shared::adaptive_level<float>(r.x, r.y, level_step, level_max, level_tolerance));
  }

  // The emission of the sample at voxel coordinate g, shaded as the GPU shades it (shading.h).
  glm::dvec3 emission(glm::dvec3 color, glm::dvec3 g, glm::dvec3 direction) const {
    if (!shading) return color;
    glm::dvec3 forward, backward;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 h(0.0);
      h[a] = 1.0;
      forward[a] = grid.filtered(g + h, filter);
      backward[a] = grid.filtered(g - h, filter);
    }
    glm::dvec3 gradient = shared::central_difference(forward, backward, gradient_scale);
    return shared::shade_blinn_phong(color, gradient, direction, lighting);
  }

  // The nested lattice (optics.h): the same candidate walk as the shader's next_candidate, in double.
  glm::dvec4 march_adaptive(const Ray& ray, double t_enter, double t_exit, uint64_t& samples) const {
    glm::dvec3 radiance(0.0), radiance_error(0.0);
    double depth = 0.0, depth_error = 0.0, transmittance = 1.0;
    const double k_end = shared::lattice_index_of(t_exit, step);
    double start = t_enter;
    double k = shared::lattice_index_of(t_enter, step);
    for (int trip = 0; trip < max_samples && k <= k_end; ++trip) {
      const double t = shared::lattice_sample_t(k, step, t_enter, t_exit);
      const glm::ivec3 cell = level_cell(ray, t);
      const double level = level_of(cell);
      if (shared::adaptive_member(k, level, k_end)) {
        double end = std::clamp(shared::adaptive_segment_end(k, level, step), start, t_exit);
        glm::dvec3 g = (ray.origin + t * ray.direction - lo) / spacing - 0.5;
        glm::dvec4 optical = tf.evaluate(grid.filtered(g, filter));
        shared::accumulate_segment(radiance, radiance_error, depth, depth_error, transmittance,
                                   emission(glm::dvec3(optical), g, ray.direction), optical.w, end - start);
        start = end;
        ++samples;
        if (shared::ray_terminated(depth, stop_depth)) break;
      }
      double next = k + 1.0;
      for (double stride = 2.0; stride <= 8.0 && stride <= shared::adaptive_stride(level); stride *= 2.0) {
        double c = shared::adaptive_jump_target(k, stride, k_end);
        if (level_cell(ray, shared::lattice_sample_t(c - 1.0, step, t_enter, t_exit)) == cell) next = std::max(next, c);
      }
      k = next;
    }
    return glm::dvec4(shared::total_radiance(radiance, radiance_error), shared::step_alpha(depth));
  }

  glm::dvec4 march(const Ray& ray, uint64_t& samples) const {
    double t_enter, t_exit;
    if (!shared::intersect_box(ray.origin, ray.direction, lo, hi, t_enter, t_exit)) return glm::dvec4(0.0);
    if (clip->active() && !clip_ray(*clip, ray.origin, ray.direction, t_enter, t_exit)) return glm::dvec4(0.0);
    if (levels != nullptr) return march_adaptive(ray, t_enter, t_exit, samples);
    glm::dvec3 radiance(0.0), radiance_error(0.0);
    double depth = 0.0;
    double depth_error = 0.0;
    double transmittance = 1.0;
    double k_first = shared::lattice_index_of(t_enter, step);
    double front = 0.0;  // pre-integration: the value at the segment's start
    for (double k = k_first; k < k_first + max_samples; k += 1.0) {
      glm::dvec2 segment = shared::lattice_segment(k, k_first, step, t_enter, t_exit);
      // Pre-integration: the segment's optics from the values at its ends, exactly integrated.
      double at = preintegration ? segment.y : shared::lattice_sample_t(k, step, t_enter, t_exit);
      glm::dvec3 g = (ray.origin + at * ray.direction - lo) / spacing - 0.5;
      double value = grid.filtered(g, filter);
      if (preintegration && k == k_first)
        front = grid.filtered((ray.origin + segment.x * ray.direction - lo) / spacing - 0.5, filter);
      glm::dvec4 optical = preintegration ? strata::preintegrated(tf, front, value) : tf.evaluate(value);
      front = value;
      shared::accumulate_segment(radiance, radiance_error, depth, depth_error, transmittance,
                                 emission(glm::dvec3(optical), g, ray.direction), optical.w, segment.y - segment.x);
      ++samples;
      if (segment.y >= t_exit || shared::ray_terminated(depth, stop_depth)) break;
    }
    return glm::dvec4(shared::total_radiance(radiance, radiance_error), shared::step_alpha(depth));
  }
};

template <class T>
Image render_typed(const Volume& volume, const TransferFunction& tf, const CameraRays& rays, int width, int height,
                   const RenderSettings& settings, const WorkControl& control, uint64_t& total_samples) {
  // Also checks the lattice's range exactly as the GPU path does.
  make_ray_cast_params(volume, whole_volume_region(volume), rays, width, height, Rect{0, 0, width, height}, settings);
  int max_samples = int(std::ceil(glm::length(volume.extent()) / settings.step)) + 2;
  RayMarcher<T> marcher{grid_of<T>(volume), tf, volume.box_lo(), volume.box_hi(), volume.spacing, settings.step,
                        termination_depth(settings.ert_transmittance), max_samples, settings.shading,
                        glm::dvec4(settings.lighting.ambient, settings.lighting.diffuse, settings.lighting.specular,
                                   settings.lighting.shininess),
                        shading_gradient_scale(volume), settings.preintegration, settings.filter, &settings.clip};
  SampleLevelGrid levels;
  if (settings.max_level > 0) {
    levels = sample_level_grid(volume, tf);
    marcher.levels = &levels;
    marcher.level_scale = level_from_world(volume);
    marcher.level_step = float(settings.step);
    marcher.level_max = float(effective_max_level(settings, volume.spacing));
    marcher.level_tolerance = float(settings.level_tolerance);
  }
  Image image(width, height);
  std::atomic<int> next_row{0};
  std::atomic<uint64_t> samples{0};
  std::mutex progress_mutex;  // one call of control.progress at a time
  int rows_done = 0;
  auto worker = [&] {
    uint64_t local = 0;
    for (int y = next_row++; y < height && !control.cancelled(); y = next_row++) {
      for (int x = 0; x < width; ++x)
        image.at(x, y) = glm::vec4(marcher.march(pixel_ray(rays, x, y, width, height), local));
      if (control.progress) {
        std::lock_guard lock(progress_mutex);
        control.progress({"reference rows", ++rows_done, height});
      }
    }
    samples += local;
  };
  std::vector<std::jthread> threads(std::max(1u, std::thread::hardware_concurrency()));
  for (auto& thread : threads) thread = std::jthread(worker);
  threads.clear();
  if (control.cancelled()) throw Cancelled();
  total_samples = samples;
  return image;
}

}  // namespace

Image render_reference(const Volume& volume, const TransferFunction& transfer_function, const CameraRays& rays,
                       int width, int height, const RenderSettings& settings, ReferenceStats* stats,
                       const WorkControl& control) {
  auto start = std::chrono::steady_clock::now();
  uint64_t samples = 0;
  Image image;
  switch (volume.type) {
    case VoxelType::uint8: image = render_typed<uint8_t>(volume, transfer_function, rays, width, height, settings, control, samples); break;
    case VoxelType::int8: image = render_typed<int8_t>(volume, transfer_function, rays, width, height, settings, control, samples); break;
    case VoxelType::uint16: image = render_typed<uint16_t>(volume, transfer_function, rays, width, height, settings, control, samples); break;
    case VoxelType::int16: image = render_typed<int16_t>(volume, transfer_function, rays, width, height, settings, control, samples); break;
    case VoxelType::float32: image = render_typed<float>(volume, transfer_function, rays, width, height, settings, control, samples); break;
  }
  if (stats != nullptr)
    *stats = {samples, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()};
  return image;
}

RenderSettings converged_settings(const Volume& volume, const RenderSettings& settings) {
  RenderSettings converged = settings;
  double finest = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z}) / 8.0;
  converged.step = std::min(settings.step, finest);
  converged.max_level = 0;  // the fixed fine lattice
  if (settings.ert_transmittance > 0.0) converged.ert_transmittance = std::min(settings.ert_transmittance, 1e-7);
  return converged;
}

namespace {

// The volume's filtered value at world point p, dispatched once on the voxel type.
double sample_filtered(const Volume& volume, glm::dvec3 p, Filter filter) {
  glm::dvec3 g = (p - volume.box_lo()) / volume.spacing - 0.5;
  switch (volume.type) {
    case VoxelType::uint8: return grid_of<uint8_t>(volume).filtered(g, filter);
    case VoxelType::int8: return grid_of<int8_t>(volume).filtered(g, filter);
    case VoxelType::uint16: return grid_of<uint16_t>(volume).filtered(g, filter);
    case VoxelType::int16: return grid_of<int16_t>(volume).filtered(g, filter);
    case VoxelType::float32: return grid_of<float>(volume).filtered(g, filter);
  }
  return 0.0;
}

}  // namespace

double sample_tricubic(const Volume& volume, glm::dvec3 p) { return sample_filtered(volume, p, Filter::cubic); }

double sample_trilinear(const Volume& volume, glm::dvec3 p) { return sample_filtered(volume, p, Filter::linear); }

}  // namespace strata
