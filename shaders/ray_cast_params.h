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
  vec4 volume_lo;     // xyz: the whole volume's box; segment lengths are clipped to it
  vec4 volume_hi;
  vec4 owned_lo;      // xyz: samples whose point p has owned_lo <= p < owned_hi belong to this
  vec4 owned_hi;      //      dispatch (a brick); infinite on the volume's own faces
  vec4 march_lo;      // xyz: the box the rays march through: the brick, padded by half a voxel
  vec4 march_hi;
  vec4 texture_lo;    // xyz: the resident voxels' box (the brick plus ghost layers)
  vec4 texel_from_world;  // xyz: 1 / that box's extent: texture coordinate = (p - texture_lo) * this
  vec4 voxel_from_world;  // xyz: 1 / spacing
  vec4 volume_dims;   // xyz: the whole volume's dims, as floats
  ivec4 resident_lo;  // xyz: the first resident voxel's index in the whole volume
  vec4 lattice;       // x: step, y: termination depth -ln(T_ert), z: value scale, w: value offset
  vec4 transfer;      // x: n - 1 for an n-texel transfer-function table
  ivec4 image;        // xy: the whole image's size in pixels
  ivec4 footprint;    // xy: first pixel of the rectangle this dispatch renders, zw: its size
};

#ifdef __cplusplus
}  // namespace strata::shared
#endif

#endif
