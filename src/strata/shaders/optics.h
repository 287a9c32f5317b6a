// The optical model: emission-absorption, integrated front to back along a fixed sample lattice.
// docs/optics.md derives these formulas; this header is the only place they are written down, and
// both the GLSL ray caster and the C++ reference renderer include it.
#ifndef STRATA_OPTICS_H
#define STRATA_OPTICS_H

#include "shared_prelude.h"

STRATA_NAMESPACE_BEGIN

// Below this optical depth 1 - exp(-tau) loses digits to cancellation in float (relative error about
// 6e-8 / tau), so a Taylor polynomial takes over. Its truncation error at the threshold is
// tau^6 / 5040 relative, about 8e-10: far below float epsilon.
#define STRATA_ALPHA_SERIES_LIMIT 0.125

// 1 - exp(-tau) for 0 <= tau < STRATA_ALPHA_SERIES_LIMIT only: expm1 in double, in float the
// Horner form of tau - tau^2/2 + tau^3/6 - tau^4/24 + tau^5/120 - tau^6/720.
STRATA_FN REAL small_step_alpha(REAL tau) {
#ifdef __cplusplus
  if constexpr (std::is_same_v<real, double>) return -std::expm1(-tau);
#endif
  return tau * (REAL(1) - tau * (REAL(1) / REAL(2)) * (REAL(1) - tau * (REAL(1) / REAL(3)) *
               (REAL(1) - tau * (REAL(1) / REAL(4)) * (REAL(1) - tau * (REAL(1) / REAL(5)) *
               (REAL(1) - tau * (REAL(1) / REAL(6)))))));
}

// Opacity of a segment of optical depth tau = sigma * length: alpha = 1 - exp(-tau), accurate to a
// few ulps from tau = 1e-30 to tau = infinity, never 0 for tau > 0, never above 1, never NaN for
// tau >= 0.
STRATA_FN REAL step_alpha(REAL tau) {
#ifdef __cplusplus
  if constexpr (std::is_same_v<real, double>) return -std::expm1(-tau);
#endif
  if (tau < REAL(STRATA_ALPHA_SERIES_LIMIT)) return small_step_alpha(tau);
  return REAL(1) - exp(-tau);
}

// Adds `term` to the compensated sum (sum, error), whose value is sum + error. Each addition's rounding
// error is recovered exactly by Fast2Sum, (sum - total) + term, and carried in `error`, so 1e5
// additions lose what about two do instead of up to 1e5 half-ulps of the running sum. This is
// Neumaier's variant of Kahan's summation without its ordering of the operands: exact while the sum
// is at least the term; where a term exceeds the sum (a ray's first samples, a dense sample behind
// thin fog) the sum at least doubles, so those lapses add up to about one ulp of the final sum. Unlike
// Kahan's form, a term of 0 leaves sum and error unchanged bit for bit (sum + 0 is sum, and the
// recovered error is (sum - sum) + 0), so a sample that adds nothing needs no update at all.
STRATA_FN void add_compensated(INOUT(REAL3) sum, INOUT(REAL3) error, REAL3 term) {
  PRECISE REAL3 total = sum + term;
  PRECISE REAL3 lost = (sum - total) + term;
  error += lost;
  sum = total;
}

// The ray's state is its premultiplied radiance, the optical depth tau accumulated so far, and the
// transmittance exp(-tau). The depth is a sum, never a running product of (1 - alpha): a product of
// 1e5 factors 1 - 1e-7 in float is off by 20% (each factor rounds by up to half an ulp of 1). The sum
// is compensated (Kahan): a plain float sum of 1e5 depths of 1e-7 is still off by 5e-4, because each
// addition to a running total near 1e-2 rounds by up to 5e-10; with the carried error term it is
// within 1e-7. The transmittance is recomputed from the depth, one exp per step.
// A step's weight T_before * alpha is T_before - T_after, which cancels badly when alpha is small;
// there the series of step_alpha takes over.
// The radiance is a compensated sum (radiance + radiance_error, add_compensated) for the same reason
// as the depth: plain, thin fog's colour drifted by up to 1e-3 relative while its alpha was exact.
// Each term's own error, from the weight, is a few float ulps and does not grow with the step count,
// so with the sum compensated a homogeneous medium's colour is as exact as its alpha (1e-7 relative
// over 1e5 steps). Dividing by alpha (a running mean colour) would also keep a homogeneous medium
// exact, but costs a division a sample and needs alpha accurate at tiny depths; the compensated sum
// costs three additions a channel and fixes any medium (docs/optics.md, "One step").
// Any sigma a float holds saturates without NaN. The GPU's tables hold sigma up to 1e38 (table_texel,
// transfer_function.hpp), so interpolating two texels never rounds past the largest float and sigma
// times a length is never inf * 0. The product may still overflow to +inf, and then the depth's
// error term is (inf - depth) - inf = NaN; but the depth is +inf, above every termination depth
// (always finite: 3e38 with termination off), so the ray ends right there and the NaN is never used.
// Clamping here instead cost about 1% of the sample rate on lavapipe.
STRATA_FN void accumulate_segment(INOUT(REAL3) radiance, INOUT(REAL3) radiance_error, INOUT(REAL) optical_depth,
                                  INOUT(REAL) depth_error, INOUT(REAL) transmittance, REAL3 emission, REAL sigma,
                                  REAL length) {
  PRECISE REAL tau = sigma * length;
  PRECISE REAL corrected = tau - depth_error;
  PRECISE REAL sum = optical_depth + corrected;
  depth_error = (sum - optical_depth) - corrected;
  optical_depth = sum;
  REAL after = exp(-optical_depth);
  // small_step_alpha, not step_alpha: SIMD lanes run both sides of step_alpha's branch, and its exp
  // there would be a second one a sample.
  REAL weight = tau < REAL(STRATA_ALPHA_SERIES_LIMIT) ? transmittance * small_step_alpha(tau) : transmittance - after;
  add_compensated(radiance, radiance_error, emission * weight);
  transmittance = after;
}

// The premultiplied radiance a ray has gathered: the value of its compensated sum.
STRATA_FN REAL3 total_radiance(REAL3 radiance, REAL3 radiance_error) { return radiance + radiance_error; }

// accumulate_segment of a segment with sigma 0, less what it leaves unchanged: the radiance gains
// exactly zero (add_compensated of 0 changes neither part of the sum), and the transmittance is
// exp(-optical_depth) again, which the caller recomputes once after several of these. The depth still moves: the compensated sum folds its carried error in.
STRATA_FN void accumulate_empty_segment(INOUT(REAL) optical_depth, INOUT(REAL) depth_error) {
  PRECISE REAL corrected = REAL(0) - depth_error;
  PRECISE REAL sum = optical_depth + corrected;
  depth_error = (sum - optical_depth) - corrected;
  optical_depth = sum;
}

// Early ray termination: stop once the transmittance exp(-tau) falls below the threshold, compared
// on the depth so no exp is needed. termination_depth must be finite (ray_cast_setup.cpp): a depth
// that overflowed to +inf then always ends the ray (see accumulate_segment).
STRATA_FN bool ray_terminated(REAL optical_depth, REAL termination_depth) {
  return optical_depth > termination_depth;
}

// The sample lattice: sample k lies at t_k = k * step from the ray origin and owns the segment
// [(k - 1/2) step, (k + 1/2) step), clipped to the part of the ray inside the volume. The lattice
// depends on the ray alone, never on the bounds of the volume or of a brick, so any split of the
// volume samples the same points with the same segment lengths.
STRATA_FN REAL lattice_index_of(REAL t, REAL step) { return floor(t / step + REAL(0.5)); }
STRATA_FN REAL lattice_segment_end(REAL k, REAL step) { return (k + REAL(0.5)) * step; }

// The clipped segment [start, end] of sample k, where k_first = lattice_index_of(t_enter) is the
// ray's first sample. It is a function of k and the ray alone, so a brick that owns sample k computes
// exactly, bit for bit, the segment the single-device render computes, and consecutive segments
// share their boundary value: the lengths sum to t_exit - t_enter with no gap and no overlap.
STRATA_FN REAL2 lattice_segment(REAL k, REAL k_first, REAL step, REAL t_enter, REAL t_exit) {
  REAL start = k == k_first ? t_enter : clamp(lattice_segment_end(k - REAL(1), step), t_enter, t_exit);
  return REAL2(start, clamp(lattice_segment_end(k, step), start, t_exit));
}

// Where sample k is taken: its lattice point, clamped into the volume.
STRATA_FN REAL lattice_sample_t(REAL k, REAL step, REAL t_enter, REAL t_exit) {
  return clamp(k * step, t_enter, t_exit);
}

// Adaptive sampling (docs/optics.md, "Adaptive sampling"): a nested lattice on the one above. A
// global macro cell of level L keeps every 2^L-th lattice point, so every lattice point stays a point
// of the base lattice and membership is a function of k and the ray alone, as ownership is.
//
// The level of a cell from its two rates (partition/sample_levels.hpp): `rate` bounds how fast sigma
// and colour * sigma change along a ray there (per world unit squared), `sigma_max` bounds sigma. The
// largest L <= max_level with (step 2^L)^2 rate <= tolerance and step 2^L sigma_max <= 1. Both tests
// only fail more as L grows (float products by powers of two are exact), so the level is a count.
STRATA_FN REAL adaptive_level_ok(REAL rate, REAL sigma_max, REAL spacing, REAL tolerance) {
  return spacing * spacing * rate <= tolerance && spacing * sigma_max <= REAL(1) ? REAL(1) : REAL(0);
}
STRATA_FN REAL adaptive_level(REAL rate, REAL sigma_max, REAL step, REAL max_level, REAL tolerance) {
  REAL level = REAL(0);
  level += max_level >= REAL(1) ? adaptive_level_ok(rate, sigma_max, step * REAL(2), tolerance) : REAL(0);
  level += max_level >= REAL(2) ? adaptive_level_ok(rate, sigma_max, step * REAL(4), tolerance) : REAL(0);
  level += max_level >= REAL(3) ? adaptive_level_ok(rate, sigma_max, step * REAL(8), tolerance) : REAL(0);
  return level;
}

// 2^level, exactly, for level 0 .. 3.
STRATA_FN REAL adaptive_stride(REAL level) {
  return level >= REAL(3) ? REAL(8) : level >= REAL(2) ? REAL(4) : level >= REAL(1) ? REAL(2) : REAL(1);
}

// Lattice point k, of level `level` (the level of the cell its point lies in), is a sample when k is a
// multiple of 2^level; the ray's last point k_end = lattice_index_of(t_exit) always is, so the
// segments reach t_exit. Exact in float below 2^24: k / 2^L and its floor are exact. Every multiple of
// 2^max_level is a sample whatever its cell's level.
STRATA_FN bool adaptive_member(REAL k, REAL level, REAL k_end) {
  REAL stride = adaptive_stride(level);
  return k == k_end || k == stride * floor(k / stride);
}

// Where the segment of sample k of `level` ends (before clamping): (k + 1/2) step at level 0, as on
// the fixed lattice, and (k + 2^(level-1)) step above, halfway to the next sample of its level. Its
// start is the running maximum of the earlier samples' ends (at least t_enter), which consecutive
// clamps carry exactly: the segment is [start, clamp(own_end, start, t_exit)] (lattice_segment's
// chain), so the lengths still sum to t_exit - t_enter. A sample whose end lies before its start
// gets length 0.
STRATA_FN REAL adaptive_segment_end(REAL k, REAL level, REAL step) {
  return (k + (level >= REAL(1) ? REAL(0.5) * adaptive_stride(level) : REAL(0.5))) * step;
}

// The candidate walk's jump: the next multiple of 2^j after k, but not past k_end. The walk from k
// (of level L) moves to the farthest such target, j = 1 .. L, whose point before it still lies in k's
// cell (cells along a ray are monotone, so every point between does, and none of them is a multiple
// of 2^j: none is a sample); without one it moves to k + 1.
STRATA_FN REAL adaptive_jump_target(REAL k, REAL stride, REAL k_end) {
  return min((floor(k / stride) + REAL(1)) * stride, k_end);
}

STRATA_NAMESPACE_END

#endif
