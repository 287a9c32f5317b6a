// Gradient shading: Blinn-Phong on the emission, with a headlight. One definition for the GLSL ray
// caster and the C++ reference (see optics.h), so the two cannot drift. docs/optics.md explains it.
#ifndef STRATA_SHADING_H
#define STRATA_SHADING_H

#include "shared_prelude.h"

STRATA_NAMESPACE_BEGIN

// The emission `color` of a sample shaded by the field's `gradient` (normalized value per world unit)
// for a ray along the unit `direction`. lighting: x ambient, y diffuse, z specular (white), w shininess
// (> 0). The light sits at the eye and shines along the ray, so light, view and half vectors are all
// -direction and n.l = n.h = |g.d| / |g|: two-sided, since a gradient's sign says which side is
// denser, not which side faces the eye. Where the gradient vanishes the normal means nothing (and in
// float it is rounding noise), so the result blends to the head-on colour color * (ambient + diffuse)
// with weight epsilon2 / (|g|^2 + epsilon2): continuous, and the same in float and double.
STRATA_FN REAL3 shade_blinn_phong(REAL3 color, REAL3 gradient, REAL3 direction, REAL4 lighting, REAL epsilon2) {
  REAL g2 = dot(gradient, gradient);
  REAL cosine = min(abs(dot(gradient, direction)) / sqrt(max(g2, REAL(1e-30))), REAL(1));
  REAL3 lit = color * (lighting.x + lighting.y * cosine) + REAL3(lighting.z * pow(cosine, lighting.w));
  REAL3 head_on = color * (lighting.x + lighting.y);
  return head_on + (lit - head_on) * (g2 / (g2 + epsilon2));
}

// Central differences of the trilinear field one voxel either side, per axis: the difference of the
// two samples times 1 / (2 spacing) gives normalized value per world unit. Reading up to two voxels
// beyond a sample's cell is why bricks keep two ghost layers (kGhostLayers).
STRATA_FN REAL3 central_difference(REAL3 forward, REAL3 backward, REAL3 inverse_two_spacing) {
  return (forward - backward) * inverse_two_spacing;
}

STRATA_NAMESPACE_END

#endif
