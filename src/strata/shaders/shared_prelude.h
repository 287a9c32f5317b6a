// The small layer that lets one header be both GLSL and C++.
//
// In GLSL the shared functions work on float. In C++ they are templates over the scalar type, so the
// double-precision reference and float unit tests run exactly the formulas the shader runs. Only names
// that mean the same in GLSL and in glm may appear in shared code (vec arithmetic, min, max, clamp, exp,
// floor, dot, normalize, cross, abs, sqrt, pow).
#ifndef STRATA_SHARED_PRELUDE_H
#define STRATA_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <cmath>
#include <type_traits>

#include <glm/glm.hpp>

#define STRATA_FN template <class real> inline
#define REAL real
#define REAL2 glm::vec<2, real>
#define REAL3 glm::vec<3, real>
#define REAL4 glm::vec<4, real>
#define INOUT(T) T&
#define OUT(T) T&
#define PRECISE  // C++ compilers do not reassociate floating point unless told to (no -ffast-math here)
#define STRATA_NAMESPACE_BEGIN namespace strata::shared { \
  using glm::clamp; using glm::cross; using glm::dot; using glm::exp; using glm::floor; \
  using glm::max; using glm::min; using glm::normalize; using glm::abs; using glm::sqrt; using glm::pow;
#define STRATA_NAMESPACE_END }
#else
#define STRATA_FN
#define REAL float
#define REAL2 vec2
#define REAL3 vec3
#define REAL4 vec4
#define INOUT(T) inout T
#define OUT(T) out T
#define PRECISE precise  // keeps the compensated sum from being simplified away
#define STRATA_NAMESPACE_BEGIN
#define STRATA_NAMESPACE_END
#endif

#endif
