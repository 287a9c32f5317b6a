// Camera rays and the ray-box intersection, shared by the GLSL ray caster and the C++ reference.
#ifndef STRATA_RAYS_H
#define STRATA_RAYS_H

#include "shared_prelude.h"

STRATA_NAMESPACE_BEGIN

// A camera as the shader sees it: for the pixel at normalized image coordinates (u, v) in [-1, 1]
// (u to the right, v up) the ray starts at origin + u * origin_du + v * origin_dv and points along
// normalize(direction + u * direction_du + v * direction_dv). A perspective camera has zero origin
// offsets; an orthographic one has zero direction offsets; an off-axis stereo eye has both.
STRATA_FN REAL2 pixel_to_image_plane(REAL2 pixel_center, REAL2 image_size) {
  REAL2 uv = pixel_center / image_size * REAL(2) - REAL2(REAL(1));
  return REAL2(uv.x, -uv.y);  // row 0 is the top of the image
}

STRATA_FN REAL3 ray_origin(REAL3 origin, REAL3 origin_du, REAL3 origin_dv, REAL2 uv) {
  return origin + uv.x * origin_du + uv.y * origin_dv;
}

STRATA_FN REAL3 ray_direction(REAL3 direction, REAL3 direction_du, REAL3 direction_dv, REAL2 uv) {
  return normalize(direction + uv.x * direction_du + uv.y * direction_dv);
}

// One axis of the slab test below: narrows [t_enter, t_exit] to the slab lo <= o + t d <= hi, or
// returns false when the ray runs parallel to it outside it.
STRATA_FN bool clip_to_slab(REAL o, REAL d, REAL lo, REAL hi, INOUT(REAL) t_enter, INOUT(REAL) t_exit) {
  if (d == REAL(0)) return o >= lo && o <= hi;
  REAL inverse = REAL(1) / d;
  REAL ta = (lo - o) * inverse;
  REAL tb = (hi - o) * inverse;
  t_enter = max(t_enter, min(ta, tb));
  t_exit = min(t_exit, max(ta, tb));
  return true;
}

// Slab test of the ray o + t d, t >= 0, against the box [lo, hi]. A zero direction component is
// handled on its own, not through 1/0 = inf, because (lo - o) * inf is NaN when o lies on the slab's
// plane. A ray that only touches an edge or face (t_enter == t_exit) misses: it has no length inside.
// An origin inside the box gives t_enter = 0. Written out per axis, not as a loop: llvmpipe counts
// the trips of every loop it does not unroll against one limit per invocation (ray_cast.comp).
STRATA_FN bool intersect_box(REAL3 o, REAL3 d, REAL3 lo, REAL3 hi, OUT(REAL) t_enter, OUT(REAL) t_exit) {
  t_enter = REAL(0);
  t_exit = REAL(3.0e38);
  bool x = clip_to_slab(o.x, d.x, lo.x, hi.x, t_enter, t_exit);
  bool y = clip_to_slab(o.y, d.y, lo.y, hi.y, t_enter, t_exit);
  bool z = clip_to_slab(o.z, d.z, lo.z, hi.z, t_enter, t_exit);
  return x && y && z && t_enter < t_exit;
}

// Clipping (core/clipping.hpp, docs/optics.md "Clipping"): narrows [t_enter, t_exit] to the visible
// half-space dot(n, x) >= offset of a plane with unit normal n, or returns false when the ray runs
// parallel to the plane on its cut side. The region is convex, so what remains is one interval; the
// caller's lattice is untouched, only its first and last segments end at the new bounds. A ray along
// the plane (dot(n, d) == 0) is decided by its origin alone, not through a division by 0.
STRATA_FN bool clip_to_half_space(REAL3 o, REAL3 d, REAL3 n, REAL offset, INOUT(REAL) t_enter, INOUT(REAL) t_exit) {
  REAL along = dot(n, d);
  REAL above = dot(n, o) - offset;  // >= 0 where the origin is visible
  if (along == REAL(0)) return above >= REAL(0);
  REAL t = -above / along;
  if (along > REAL(0)) t_enter = max(t_enter, t);
  else t_exit = min(t_exit, t);
  return true;
}

// The crop box's part of the rule: the slab test again, on [t_enter, t_exit] as the volume's box
// left it, so a crop box equal to the volume's box leaves both bounds as they were, bit for bit.
STRATA_FN bool clip_to_crop(REAL3 o, REAL3 d, REAL3 lo, REAL3 hi, INOUT(REAL) t_enter, INOUT(REAL) t_exit) {
  bool x = clip_to_slab(o.x, d.x, lo.x, hi.x, t_enter, t_exit);
  bool y = clip_to_slab(o.y, d.y, lo.y, hi.y, t_enter, t_exit);
  bool z = clip_to_slab(o.z, d.z, lo.z, hi.z, t_enter, t_exit);
  return x && y && z;
}

STRATA_NAMESPACE_END

#endif
