#pragma once
// Empty-space skipping's host side: a min/max grid of macro cells over one brick slot's resident
// voxels, and its classification against the GPU transfer-function table into an occupancy grid the
// ray caster's shader reads (shaders/ray_cast.comp, empty_run).
//
// Macro cell c (per axis) covers texel coordinates [c M, (c + 1) M) of the resident box (M =
// STRATA_MACRO_CELL_SIZE; texel coordinate = voxel index + 1/2). A trilinear sample there reads voxels
// c M - 1 .. (c + 1) M, a tricubic B-spline sample one more on each side, c M - 2 .. (c + 1) M + 1:
// those are the voxels the cell's range covers (clamped to the box, as clamp-to-edge does). Both
// filters are convex combinations of the voxels they read, so the range bounds every sample. The nearest voxel boundary a sample's neighbourhood changes at is half a voxel
// from the cell's faces, so the shader's and the sampler's float rounding of positions never reads a
// voxel outside the range.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "strata/shaders/ray_cast_params.h"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/partition/transparency.hpp"
#include "strata/core/volume.hpp"

namespace strata {

inline constexpr int kMacroCellSize = STRATA_MACRO_CELL_SIZE;

struct MacroCellGrid {
  glm::ivec3 cells{0};
  // Per cell, x fastest: the normalized values (as the shader maps texels) spanned by its voxels;
  // -inf / +inf where a voxel is not finite.
  std::vector<double> lo, hi;
  // Per cell: every voxel's texel is exactly 0. Filtering zeros gives exactly 0 in any float
  // arithmetic, so such a cell's samples all take the one value zero_value, exactly as the shader
  // computes it: no widening is needed (a transfer function rising from 0 leaves zero-valued
  // space empty, as in scenes/sparse.json).
  std::vector<std::uint8_t> zero;
  float zero_value = 0.0f;
};

// Macro cells along an axis of n resident voxels.
int macro_cells(int voxels);
glm::ivec3 macro_cells(glm::ivec3 resident_size);

// The grid of `region`'s resident box of `volume` (which holds the whole volume). Thread-safe.
MacroCellGrid macro_cell_ranges(const Volume& volume, const BrickRegion& region);

// Per cell: 0 where every sample in it has sigma exactly 0 both for point samples and for
// pre-integrated segments (Transparency, the one emptiness rule); kEmptyForPointSamples where only the
// first holds; 255 where neither does. A cell of zero texels is checked at the exact table positions
// of zero_value instead of with a margin.
inline constexpr std::uint8_t kEmptyForPointSamples = 128;
std::vector<std::uint8_t> classify_macro_cells(const MacroCellGrid& grid, const Transparency& transparency);

}  // namespace strata
