// Gradient shading: Blinn-Phong on the emission, with a headlight. One definition for the GLSL ray
// caster and the C++ reference (see optics.h), so the two cannot drift. docs/optics.md explains it.
#ifndef STRATA_SHADING_H
#define STRATA_SHADING_H

#include "shared_prelude.h"

STRATA_NAMESPACE_BEGIN

// The emission `color` of a sample shaded by the field's `gradient` for a ray along the unit
// `direction`. The gradient is in units of epsilon, 1e-3 normalized value per voxel of the finest
// spacing (shading_gradient_scale, ray_cast_setup.hpp): far above float noise in flat regions and far
// below any surface worth shading. lighting: x ambient, y diffuse, z specular (white), w shininess
// (> 0). The light sits at the eye and shines along the ray, so light, view and half vectors are all
// -direction and n.l = n.h = |g.d| / |g|: two-sided, since a gradient's sign says which side is
// denser, not which side faces the eye. Where the gradient vanishes the normal means nothing (and in
// float it is rounding noise), so the result blends to the head-on colour color * (ambient + diffuse)
// with weight 1 / (|g|^2 + 1): continuous, and the same in float and double.
// Nothing is squared before the gradient is divided by its largest component, so no spacing and no
// float volume's values overflow to inf or underflow to 0 / 0 (both made NaN pixels): the direction
// is exact for components up to 1e30 (beyond, a float volume's values lie absurdly far outside its
// range and the clamp may bend it), and the weight is 1 to float precision from |g| = 1e4 on.
STRATA_FN REAL3 shade_blinn_phong(REAL3 color, REAL3 gradient, REAL3 direction, REAL4 lighting) {
  REAL3 g = clamp(gradient, REAL3(-1e30), REAL3(1e30));
  REAL largest = max(max(abs(g.x), abs(g.y)), abs(g.z));
  REAL3 unit = g / max(largest, REAL(1e-30));  // its largest component is 1 (or all are 0)
  REAL unit2 = dot(unit, unit);
  REAL cosine = min(abs(dot(unit, direction)) / sqrt(max(unit2, REAL(1e-30))), REAL(1));
  REAL3 lit = color * (lighting.x + lighting.y * cosine) + REAL3(lighting.z * pow(cosine, lighting.w));
  REAL3 head_on = color * (lighting.x + lighting.y);
  REAL capped = min(largest, REAL(1e15));
  REAL g2 = capped * capped * unit2;
  return head_on + (lit - head_on) * (g2 / (g2 + REAL(1)));
}

// Central differences of the filtered field one voxel either side, per axis, times `scale`
// (shading_gradient_scale: value scale / (2 spacing epsilon)) to give the gradient in units of
// epsilon. Reading up to two voxels beyond a sample's cell is why bricks keep two ghost layers
// (kGhostLayers).
STRATA_FN REAL3 central_difference(REAL3 forward, REAL3 backward, REAL3 scale) { return (forward - backward) * scale; }

STRATA_NAMESPACE_END

#endif
