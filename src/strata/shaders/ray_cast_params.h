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

// One eye's rays: see rays.h for the six camera vectors.
// The ray caster's loop makes at most this many trips per ray (llvmpipe ends a shader's loops after
// 65535 trips in all, counting every loop it does not unroll), each taking or skipping
// STRATA_SAMPLES_PER_TRIP samples.
#define STRATA_MAX_MARCH_ITERATIONS 65534
// A trip of the march takes (or skips past) at least this many samples. Eight measured slower on
// lavapipe: the lanes of a SIMD vector run a trip in lockstep, so a longer trip wastes more samples
// of the lanes whose rays have ended.
#define STRATA_SAMPLES_PER_TRIP 4
#define STRATA_MAX_SAMPLES_PER_RAY (STRATA_SAMPLES_PER_TRIP * STRATA_MAX_MARCH_ITERATIONS)
// Voxels per axis of a macro cell of the empty-space-skipping grid (engine/macro_cells.hpp): big
// enough that a skip passes many samples, small enough to fit around the sparse scene's sphere.
#define STRATA_MACRO_CELL_SIZE 8

// The ray caster's descriptor bindings and specialization constants: one numbering for the shaders'
// layout qualifiers (ray_cast.comp, sampling_loop.comp) and RayCaster's descriptor set layout, its
// descriptor writes and its pipeline variants (bit i of a variant is constant i).
#define STRATA_BINDING_VOLUME 0
#define STRATA_BINDING_TRANSFER_FUNCTION 1
#define STRATA_BINDING_PARAMS 2
#define STRATA_BINDING_RADIANCE 3
#define STRATA_BINDING_SAMPLE_COUNTS 4
#define STRATA_BINDING_OCCUPANCY 5
#define STRATA_BINDING_PREINTEGRATED 6
#define STRATA_BINDING_SAMPLE_LEVELS 7
#define STRATA_BINDING_COUNT 8
#define STRATA_CONSTANT_BRICKED 0
#define STRATA_CONSTANT_SKIPPING 1
#define STRATA_CONSTANT_SHADING 2
#define STRATA_CONSTANT_PREINTEGRATION 3
#define STRATA_CONSTANT_CUBIC 4
#define STRATA_CONSTANT_ADAPTIVE 5
#define STRATA_CONSTANT_CLIPPING 6
#define STRATA_CONSTANT_COUNT 7
// Clipping planes a render takes at most (core/clipping.hpp, kMaxClipPlanes).
#define STRATA_MAX_CLIP_PLANES 6
// Adaptive sampling (max_level <= 3; optics.h, ray_cast.comp): a brick begins its march this many
// lattice points before the first it can own.
#define STRATA_ADAPTIVE_BACKOFF 14

struct EyeRays {
  vec4 origin;
  vec4 origin_du;
  vec4 origin_dv;
  vec4 direction;
  vec4 direction_du;
  vec4 direction_dv;
};

struct RayCastParams {
  EyeRays eye[2];     // a stereo pair renders both eyes in one dispatch; mono uses eye[0]
  ivec4 footprint[2]; // per eye: xy the first pixel of the rectangle rendered, zw its size
  ivec4 image;        // xy: one eye's image size in pixels, z: eyes (1 or 2), w: output row of eye 1
  vec4 volume_lo;     // xyz: the whole volume's box; segment lengths are clipped to it
  vec4 volume_hi;
  vec4 owned_lo;      // xyz: samples whose point p has owned_lo <= p < owned_hi belong to this
  vec4 owned_hi;      //      dispatch (a brick); infinite on the volume's own faces
  vec4 march_lo;      // xyz: the box the rays march through: the brick, padded by half a voxel
  vec4 march_hi;
  vec4 texture_lo;    // xyz: the resident voxels' box (the brick plus ghost layers)
  vec4 texel_from_world;  // xyz: 1 / that box's extent: texture coordinate = (p - texture_lo) * this
  vec4 lattice;       // x: step, y: termination depth -ln(T_ert), z: value scale, w: value offset
  vec4 transfer;      // x: n - 1 for an n-texel transfer-function table
  vec4 cells;         // xyz: macro cells per axis of the resident box (empty-space skipping)
  vec4 cell_from_world;  // xyz: macro-cell coordinate = (p - texture_lo) * this
  vec4 lighting;      // shading: x ambient, y diffuse, z specular, w shininess (shading.h)
  vec4 gradient_delta;   // xyz: one voxel in texture coordinates per axis
  vec4 gradient_scale;   // xyz: texel differences to the gradient in units of epsilon (shading.h)
  vec4 preintegration;   // x: n - 1 for the n x n pre-integrated table
  vec4 adaptive;         // adaptive sampling: x max level in effect, y the level tolerance
  vec4 level_cells;      // xyz: global macro cells per axis (the volume's box, not the brick's)
  vec4 level_from_world; // xyz: global macro-cell coordinate = (p - volume_lo) * this
  vec4 crop_lo;          // clipping (rays.h, clip_to_crop): xyz the crop box; the volume's box without one
  vec4 crop_hi;
  vec4 clip_plane[STRATA_MAX_CLIP_PLANES];  // xyz unit normal, w offset: visible where dot(n, p) >= w;
                                            // unused ones (0, 0, 0, -1) keep every ray
};

#ifdef __cplusplus
}  // namespace strata::shared
#endif

#endif
