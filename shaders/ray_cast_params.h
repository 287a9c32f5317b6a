// The ray caster's uniform block, one definition for GLSL (std140) and C++. Every member is a
// 16-byte vector so the two layouts agree without padding rules.
#ifndef STRATA_RAY_CAST_PARAMS_H
#define STRATA_RAY_CAST_PARAMS_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace strata::shared {
using vec4 = glm::vec4;
using ivec4 = glm::ivec4;
#endif

struct RayCastParams {
  vec4 origin;        // xyz: see rays.h for the six camera vectors
  vec4 origin_du;
  vec4 origin_dv;
  vec4 direction;
  vec4 direction_du;
  vec4 direction_dv;
  vec4 volume_lo;     // xyz: the volume's box; segment lengths are clipped to it
  vec4 volume_hi;
  vec4 texel_from_world;  // xyz: 1 / box extent, so texture coordinate = (p - lo) * this
  vec4 lattice;       // x: step, y: termination depth -ln(T_ert), z: value scale, w: value offset
  vec4 transfer;      // x: n - 1 for an n-texel transfer-function table
  ivec4 image;        // xy: image size in pixels, z: most samples a ray may take
};

#ifdef __cplusplus
}  // namespace strata::shared
#endif

#endif
