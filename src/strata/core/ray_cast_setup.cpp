#include "strata/core/ray_cast_setup.hpp"

#include "strata/core/number_text.hpp"
#include "strata/core/preintegration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace strata {
namespace {

// A float-representable "infinity" for open brick faces, and the termination depth with termination
// off: finite, so a depth that overflowed to +inf still ends the ray (optics.h, ray_terminated).
constexpr double kUnbounded = 3.0e38;
// Where shade_blinn_phong clamps a gradient anyway (shading.h): a float volume with a tiny range would
// otherwise need a scale beyond float.
constexpr double kMaxGradientScale = 1e30;

glm::vec4 v4(glm::dvec3 v, double w = 0.0) { return glm::vec4(glm::dvec4(v, w)); }

// The farthest point of the volume's box from any of the rays' origins.
double farthest_reach(const Volume& volume, const CameraRays& rays) {
  double origin_spread = glm::length(rays.origin_du) + glm::length(rays.origin_dv);
  double farthest = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    glm::dvec3 c(corner & 1 ? volume.box_hi().x : volume.box_lo().x, corner & 2 ? volume.box_hi().y : volume.box_lo().y,
                 corner & 4 ? volume.box_hi().z : volume.box_lo().z);
    farthest = std::max(farthest, glm::length(c - rays.origin) + origin_spread);
  }
  return farthest;
}

// Lattice indices are floats in the shader: k = t / step must stay below 2^24 to be exact, so the
// farthest point of the box seen from any ray origin bounds the step.
double smallest_lattice_step(double farthest) { return farthest / double(1 << 24); }

// A ray's chord through the box, plus the two samples of its ends, within the ray caster's loop.
double smallest_sample_step(const Volume& volume) {
  return glm::length(volume.extent()) / (double(STRATA_MAX_SAMPLES_PER_RAY) - 2.0);
}

}  // namespace

static_assert(kMaxClipPlanes == STRATA_MAX_CLIP_PLANES);

void set_clipping(shared::RayCastParams& p, const Volume& volume, const Clipping& clip) {
  if (std::string problem = clipping_problem(clip); !problem.empty()) throw InputError(problem);
  p.crop_lo = v4(clip.crop ? clip.crop->lo : volume.box_lo());
  p.crop_hi = v4(clip.crop ? clip.crop->hi : volume.box_hi());
  for (int i = 0; i < STRATA_MAX_CLIP_PLANES; ++i) {
    if (std::size_t(i) >= clip.planes.size()) {
      p.clip_plane[i] = glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
      continue;
    }
    ClipPlane plane = unit_plane(clip.planes[std::size_t(i)]);
    p.clip_plane[i] = v4(plane.normal, plane.offset);
  }
}

std::string lattice_range_problem(const Volume& volume, const CameraRays& rays, double step) {
  if (!std::isfinite(step) || !(step > 0.0)) return number_text(step) + " is not a finite number > 0";
  double farthest = farthest_reach(volume, rays);
  if (step < smallest_lattice_step(farthest))
    return number_text(step) + " is too small for this view: rays reach " + number_text(farthest) +
           " world units from the eye, more than 2^24 = 16777216 steps (" + number_text(farthest / step) + ")";
  if (step < smallest_sample_step(volume))
    return number_text(step) + " is too small for this volume: a ray through it would take " +
           number_text(glm::length(volume.extent()) / step + 2.0) + " samples, more than the ray caster's " +
           std::to_string(STRATA_MAX_SAMPLES_PER_RAY);
  return {};
}

double smallest_step(const Volume& volume, const CameraRays& rays) {
  return std::max(smallest_lattice_step(farthest_reach(volume, rays)), smallest_sample_step(volume));
}

double termination_depth(double ert_transmittance) {
  return ert_transmittance > 0.0 ? -std::log(ert_transmittance) : kUnbounded;
}

glm::dvec3 shading_gradient_scale(const Volume& volume) {
  double finest = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  glm::dvec3 scale = finest / (2e-3 * volume.spacing);  // 1 / (2 spacing epsilon), epsilon = 1e-3 / finest
  // The GPU scales raw texel differences by value_scale times this; capped so that stays a float.
  return glm::min(scale, glm::dvec3(kMaxGradientScale / volume.texture_value_scale_offset().x));
}

SampleReach sample_reach(const RenderSettings& settings, glm::dvec3 spacing) {
  SampleReach reach;
  // A point d voxels past a face reads voxels up to floor(d + 1/2) past it with the trilinear cell,
  // at most ceil(d) + 1; the step is capped so the count stays an int for any accepted scene.
  const double half_step_voxels = 0.5 * settings.step / std::min({spacing.x, spacing.y, spacing.z});
  const int segment_ends = settings.preintegration ? int(std::ceil(std::min(half_step_voxels, 1e6))) : 0;
  reach.values = 1 + (settings.filter == Filter::cubic ? 1 : 0) + segment_ends;
  reach.ghosts = std::max(kGhostLayers, reach.values + (settings.shading ? 1 : 0));
  return reach;
}

BrickRegion whole_volume_region(const Volume& volume) {
  return {glm::ivec3(0), volume.dims, glm::ivec3(0), volume.dims};
}

BrickRegion brick_region(const Volume& volume, glm::ivec3 lo, glm::ivec3 hi, int ghost) {
  return {lo, hi, glm::max(lo - ghost, glm::ivec3(0)), glm::min(hi + ghost, volume.dims)};
}

std::pair<glm::dvec3, glm::dvec3> world_box(const Volume& volume, glm::ivec3 lo, glm::ivec3 hi) {
  return {volume.box_lo() + glm::dvec3(lo) * volume.spacing, volume.box_lo() + glm::dvec3(hi) * volume.spacing};
}

bool brick_clipped_away(const Clipping& clip, const Volume& volume, glm::ivec3 lo, glm::ivec3 hi) {
  if (!clip.active()) return false;
  auto [box_lo, box_hi] = world_box(volume, lo, hi);
  const double margin = 0.5 * std::max({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  return box_clipped_away(clip, box_lo, box_hi, margin);
}

int transfer_table_size(const TransferFunction& transfer_function) {
  const std::vector<ControlPoint>& points = transfer_function.points();
  double narrowest = 1.0;
  for (std::size_t i = 1; i < points.size(); ++i) narrowest = std::min(narrowest, points[i].value - points[i - 1].value);
  int n = kMinTransferTableSize;
  while (n < kMaxTransferTableSize && narrowest * double(n - 1) < double(kTableTexelsPerInterval)) n *= 2;
  return n;
}

shared::RayCastParams make_ray_cast_params(const Volume& volume, const BrickRegion& region, const CameraRays& rays,
                                           int width, int height, Rect footprint, const RenderSettings& settings) {
  return make_ray_cast_params(volume, region, std::span(&rays, 1), width, height, std::span(&footprint, 1), settings);
}

shared::RayCastParams make_ray_cast_params(const Volume& volume, const BrickRegion& region,
                                           std::span<const CameraRays> eyes, int width, int height,
                                           std::span<const Rect> footprints, const RenderSettings& settings) {
  if (eyes.empty() || eyes.size() > 2 || footprints.size() != eyes.size())
    throw std::invalid_argument("make_ray_cast_params: one or two eyes, each with a footprint");
  for (const CameraRays& rays : eyes)
    if (std::string problem = lattice_range_problem(volume, rays, settings.step); !problem.empty())
      throw InputError("render.step: " + problem);
  if (std::string problem = adaptive_settings_problem(settings); !problem.empty()) throw InputError(problem);
  auto [brick_lo, brick_hi] = world_box(volume, region.voxels_lo, region.voxels_hi);
  auto [resident_lo, resident_hi] = world_box(volume, region.resident_lo, region.resident_hi);
  // A brick face on the volume's boundary is open: the samples clamped onto the boundary are the
  // brick's. Interior faces are half-open, [lo, hi), so each sample has exactly one owner; both
  // bricks beside a face compute its plane from the same double, so they agree on it in float too.
  glm::dvec3 owned_lo = brick_lo, owned_hi = brick_hi;
  for (int a = 0; a < 3; ++a) {
    if (region.voxels_lo[a] == 0) owned_lo[a] = -kUnbounded;
    if (region.voxels_hi[a] == volume.dims[a]) owned_hi[a] = kUnbounded;
  }
  glm::dvec3 pad = 0.5 * volume.spacing;
  glm::dvec2 value_map = volume.texture_value_scale_offset();

  shared::RayCastParams p{};
  for (std::size_t e = 0; e < eyes.size(); ++e) {
    p.eye[e] = {v4(eyes[e].origin),    v4(eyes[e].origin_du),    v4(eyes[e].origin_dv),
                v4(eyes[e].direction), v4(eyes[e].direction_du), v4(eyes[e].direction_dv)};
    p.footprint[e] = glm::ivec4(footprints[e].x, footprints[e].y, footprints[e].width, footprints[e].height);
  }
  p.volume_lo = v4(volume.box_lo());
  p.volume_hi = v4(volume.box_hi());
  p.owned_lo = v4(owned_lo);
  p.owned_hi = v4(owned_hi);
  p.march_lo = v4(glm::max(brick_lo - pad, volume.box_lo()));
  p.march_hi = v4(glm::min(brick_hi + pad, volume.box_hi()));
  p.texture_lo = v4(resident_lo);
  p.texel_from_world = v4(1.0 / (resident_hi - resident_lo));
  p.lattice = glm::vec4(glm::dvec4(settings.step, termination_depth(settings.ert_transmittance), value_map.x,
                                   value_map.y));
  p.transfer = glm::vec4(0.0f);  // the caller's table: RayCaster sets it (transfer_table_size)
  p.image = glm::ivec4(width, height, int(eyes.size()), footprints[0].height);
  glm::ivec3 resident = region.resident_hi - region.resident_lo;
  glm::ivec3 cells = (resident + STRATA_MACRO_CELL_SIZE - 1) / STRATA_MACRO_CELL_SIZE;
  p.cells = glm::vec4(glm::max(cells, glm::ivec3(1)), 0.0f);
  p.lighting = glm::vec4(glm::dvec4(settings.lighting.ambient, settings.lighting.diffuse, settings.lighting.specular,
                                    settings.lighting.shininess));
  p.gradient_delta = v4(1.0 / glm::dvec3(resident));
  p.gradient_scale = v4(value_map.x * shading_gradient_scale(volume));  // the texture holds raw values
  p.preintegration = glm::vec4(float(kPreintegrationTableSize - 1), 0.0f, 0.0f, 0.0f);
  p.cell_from_world = v4(glm::dvec3(resident) / (double(STRATA_MACRO_CELL_SIZE) * (resident_hi - resident_lo)));
  // The global macro-cell grid of adaptive sampling (partition/sample_levels.hpp): anchored at the
  // volume's box, the same numbers for every brick.
  p.adaptive = glm::vec4(float(effective_max_level(settings, volume.spacing)), float(settings.level_tolerance), 0.0f, 0.0f);
  glm::ivec3 level_cells = (volume.dims + STRATA_MACRO_CELL_SIZE - 1) / STRATA_MACRO_CELL_SIZE;
  p.level_cells = glm::vec4(glm::max(level_cells, glm::ivec3(1)), 0.0f);
  p.level_from_world = v4(1.0 / (double(STRATA_MACRO_CELL_SIZE) * volume.spacing));
  set_clipping(p, volume, settings.clip);
  return p;
}

int effective_max_level(const RenderSettings& settings, glm::dvec3 spacing) {
  int level = std::clamp(settings.max_level, 0, kMaxSampleLevel);
  const double half_cell = 0.5 * STRATA_MACRO_CELL_SIZE * std::min({spacing.x, spacing.y, spacing.z});
  while (level > 0 && std::ldexp(settings.step, level - 1) > half_cell) --level;
  return level;
}

std::string adaptive_settings_problem(const RenderSettings& settings) {
  if (settings.max_level < 0 || settings.max_level > kMaxSampleLevel)
    return "render.max_level: " + std::to_string(settings.max_level) + " is not in [0, 3]";
  if (settings.max_level == 0) return {};
  if (!std::isfinite(settings.level_tolerance) || !(settings.level_tolerance > 0.0))
    return "render.level_tolerance: must be a finite number > 0";
  if (settings.preintegration)
    return "render.max_level: adaptive sampling does not combine with render.preintegration (set max_level 0)";
  return {};
}

}  // namespace strata
