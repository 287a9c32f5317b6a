#include "ray_cast_setup.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace strata {
namespace {

glm::vec4 v4(glm::dvec3 v, double w = 0.0) { return glm::vec4(glm::dvec4(v, w)); }

}  // namespace

double termination_depth(double ert_transmittance) {
  return ert_transmittance > 0.0 ? -std::log(ert_transmittance) : 3.0e38;
}

shared::RayCastParams make_ray_cast_params(const Volume& volume, const CameraRays& rays, int width, int height,
                                           const RenderSettings& settings) {
  // Lattice indices are floats in the shader: k = t / step must stay below 2^24 to be exact, so the
  // farthest point of the box seen from any ray origin bounds the step.
  double origin_spread = glm::length(rays.origin_du) + glm::length(rays.origin_dv);
  double farthest = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    glm::dvec3 c(corner & 1 ? volume.box_hi().x : volume.box_lo().x, corner & 2 ? volume.box_hi().y : volume.box_lo().y,
                 corner & 4 ? volume.box_hi().z : volume.box_lo().z);
    farthest = std::max(farthest, glm::length(c - rays.origin) + origin_spread);
  }
  if (!(settings.step > 0.0) || farthest / settings.step > double(1 << 24))
    throw InputError("render.step: " + std::to_string(settings.step) + " is too small for this view: rays reach " +
                     std::to_string(farthest) + " world units, more than 2^24 steps");
  double samples = std::ceil(glm::length(volume.extent()) / settings.step) + 2.0;
  glm::dvec2 value_map = volume.texture_value_scale_offset();
  shared::RayCastParams p{};
  p.origin = v4(rays.origin);
  p.origin_du = v4(rays.origin_du);
  p.origin_dv = v4(rays.origin_dv);
  p.direction = v4(rays.direction);
  p.direction_du = v4(rays.direction_du);
  p.direction_dv = v4(rays.direction_dv);
  p.volume_lo = v4(volume.box_lo());
  p.volume_hi = v4(volume.box_hi());
  p.texel_from_world = v4(1.0 / volume.extent());
  p.lattice = glm::vec4(glm::dvec4(settings.step, termination_depth(settings.ert_transmittance), value_map.x,
                                   value_map.y));
  p.transfer = glm::vec4(float(kTransferTableSize - 1), 0.0f, 0.0f, 0.0f);
  p.image = glm::ivec4(width, height, int(samples), 0);
  return p;
}

}  // namespace strata
