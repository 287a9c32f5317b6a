#pragma once
// The one emptiness rule: which normalized values the ray caster sees as transparent through the GPU's
// tables of the transfer function. Empty-space skipping (macro_cells), the partition's empty bricks
// (brick_partition) and each time step's empty bricks (brick_emptiness) all ask it, so skipping is
// lossless exactly once: values called transparent are values every lookup of which reads only texels
// of sigma 0, in the point table (transfer_table_size texels, read by transfer_function_at) and, for a
// test of both, in the pre-integrated table (kPreintegrationTableSize^2, preintegrated_at).
//
// Owns prefix counts of the tables' opaque texels, built once from a TransferFunction; each query is
// O(1). Immutable after construction: any thread may call it.
#include <span>
#include <vector>

#include "strata/core/transfer_function.hpp"

namespace strata {

class Transparency {
 public:
  explicit Transparency(const TransferFunction& tf);

  // Every point-sample lookup of a value in [lo, hi] (normalized; clamped to [0, 1] as the shader does)
  // reads texels of sigma 0. A lookup at v reads texels floor(x) and floor(x) + 1 at x = v (n - 1); a
  // texel of margin either side covers the float rounding of a value computed from the same voxel.
  bool points_transparent(double lo, double hi) const;
  // Every pre-integrated segment whose two ends lie in [lo, hi] reads texels of sigma 0: texel (i, j)
  // has sigma 0 exactly when sigma is 0 on all of [i, j] / (n - 1), so the segments are transparent
  // when sigma is 0 across the texels the range can read.
  bool segments_transparent(double lo, double hi) const;
  // Both, the test for a brick or a cell skipped whichever pipeline renders it.
  bool transparent(double lo, double hi) const { return points_transparent(lo, hi) && segments_transparent(lo, hi); }

  // The same for one float value, read with the shader's exact float operations (no margin): at a whole
  // texel position the next texel's weight is exactly 0 and its value does not matter. For cells that
  // hold only the texel 0 (macro_cells).
  bool point_value_transparent(float v) const;
  bool segment_value_transparent(float v) const;

 private:
  // The texels [first, last] of a table a lookup can read.
  struct TexelSpan {
    int first, last;
  };
  static TexelSpan texels_of_range(double lo, double hi, int n);
  static TexelSpan texels_of_value(float v, int n);
  bool points_empty(TexelSpan t) const;
  bool segments_empty(TexelSpan t) const;

  int point_texels_;  // transfer_table_size: the point table's texels
  // opaque_points_[i]: how many of the point table's texels before i have sigma != 0.
  std::vector<int> opaque_points_;
  // For the pre-integrated table's positions p_i = i / (n - 1): opaque_at_[i] counts the positions
  // before i where sigma != 0, opaque_between_[i] the intervals [p_k, p_k+1], k < i, where sigma is
  // somewhere != 0. Sigma is 0 on [p_first, p_last] when both counts say none in the span.
  std::vector<int> opaque_at_, opaque_between_;
};

}  // namespace strata
