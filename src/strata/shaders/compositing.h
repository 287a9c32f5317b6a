// Sort-last compositing: the premultiplied "over" operator. This header is the only place the formula
// is written down; the GLSL compositor (composite.comp) and the C++ one (compositor/over.hpp) both
// include it, so the GPU and CPU paths blend with the same operations in the same order.
#ifndef STRATA_COMPOSITING_H
#define STRATA_COMPOSITING_H

#include "shared_prelude.h"

// A compiler may fuse a * b + c into one rounding; `precise` forbids it in GLSL, so the shader rounds
// as the C++ build does (x86-64 baseline: no FMA). A C++ build with -mfma or -march=native would
// need -ffp-contract=off to keep the GPU and CPU compositors bitwise equal.
#ifdef __cplusplus
#define STRATA_PRECISE
#else
#define STRATA_PRECISE precise
#endif

STRATA_NAMESPACE_BEGIN

// `front` over `back`, both premultiplied. Associative, so partial images can be merged in any
// grouping as long as their visibility order is kept; transparent (0) is its identity.
STRATA_FN REAL4 over(REAL4 front, REAL4 back) {
  STRATA_PRECISE REAL4 blended = front + (REAL(1) - front.a) * back;
  return blended;
}

STRATA_NAMESPACE_END

#endif
