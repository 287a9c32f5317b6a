#pragma once
// The closed form of a homogeneous box cut by a crop box and planes: the chord of the ray o + t d,
// t >= 0, through box ∩ crop ∩ {dot(n, x) >= offset}, in long double and by its own arithmetic (not
// shaders/rays.h's), so a wrong rule there shows as a difference here.
#include <algorithm>
#include <vector>

#include <glm/glm.hpp>

#include <strata/core/clipping.hpp>

namespace strata::testing {

inline double clipped_chord(glm::dvec3 o, glm::dvec3 d, glm::dvec3 lo, glm::dvec3 hi, const Clipping& clip) {
  long double enter = 0.0L, exit = 1e300L;
  auto slabs = [&](glm::dvec3 a, glm::dvec3 b) {
    for (int axis = 0; axis < 3; ++axis) {
      if (d[axis] == 0.0) {
        if (o[axis] < a[axis] || o[axis] > b[axis]) exit = -1.0L;
        continue;
      }
      long double t1 = (a[axis] - (long double)o[axis]) / d[axis], t2 = (b[axis] - (long double)o[axis]) / d[axis];
      enter = std::max(enter, std::min(t1, t2));
      exit = std::min(exit, std::max(t1, t2));
    }
  };
  slabs(lo, hi);
  if (clip.crop) slabs(clip.crop->lo, clip.crop->hi);
  for (const ClipPlane& p : clip.planes) {
    long double along = (long double)p.normal.x * d.x + (long double)p.normal.y * d.y + (long double)p.normal.z * d.z;
    long double above = (long double)p.normal.x * o.x + (long double)p.normal.y * o.y +
                        (long double)p.normal.z * o.z - p.offset;
    if (along == 0.0L) {
      if (above < 0.0L) exit = -1.0L;
    } else if (along > 0.0L) {
      enter = std::max(enter, -above / along);
    } else {
      exit = std::min(exit, -above / along);
    }
  }
  return exit > enter ? double(exit - enter) : 0.0;
}

// An oblique plane and a crop box that together cut a corner and a slab off the box [-1, 1]^3.
inline Clipping oblique_cut() {
  Clipping clip;
  clip.planes.push_back({{0.3, -0.5, 0.8}, 0.1});
  clip.crop = CropBox{{-0.7, -1.5, -0.45}, {0.85, 0.6, 2.0}};
  return clip;
}

}  // namespace strata::testing
