#pragma once
// Adaptive sampling's level rule, in one place for the GPU path (RayCaster uploads the grid) and the
// CPU reference (docs/optics.md, "Adaptive sampling").
//
// The grid is GLOBAL: one entry per macro cell of STRATA_MACRO_CELL_SIZE^3 voxels anchored at the
// volume's box (cell c covers voxels [c M, (c + 1) M) along each axis), never at a brick's resident
// box, so every brick, device and rank reads the same entry for the same point. A point p lies in cell
// clamp(floor((p - volume_lo) * level_from_world), 0, cells - 1).
//
// Per cell it holds two step-independent rates, as floats (the shader's R32G32 texels):
//   rate       a bound on |d sigma / dt| and |d (colour * sigma) / dt| along any ray (per world unit
//              squared): g * s, with g = sqrt(3) * the largest neighbour-voxel difference over spacing
//              (a bound on |dv/dt| of trilinear and B-spline samples along a unit direction) and s the
//              GPU table's largest slope of sigma and of colour * sigma over the value range;
//   sigma_max  the table's largest sigma over the value range.
// Both are taken over the cell dilated by its 26 neighbours, so a segment reaching half a cell beyond
// its cell (the level cap below) is covered, filters included. A cell whose dilated voxels are all
// equal (constant) or whose range reads only texels of sigma 0 (transparent) gets rate 0 and
// sigma_max 0: the max level. The level for a step then is optics.h's adaptive_level, evaluated in
// float by the shader and by sample_level below alike.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/ray_cast_setup.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"

namespace strata {

struct SampleLevelGrid {
  glm::ivec3 cells{0};
  std::vector<glm::vec2> rates;  // per cell, x fastest: (rate, sigma_max)
  glm::vec2 at(glm::ivec3 c) const {
    return rates[(std::size_t(c.z) * std::size_t(cells.y) + std::size_t(c.y)) * std::size_t(cells.x) + std::size_t(c.x)];
  }
};

// The grid of `volume`, which must hold every voxel (throws InputError naming render.max_level when it
// holds only a box, as an MPI rank does). One pass over the voxels.
SampleLevelGrid sample_level_grid(const Volume& volume, const TransferFunction& transfer_function);

// The global cell grid's map: cell coordinate = (p - volume_lo) * level_from_world.
glm::dvec3 level_from_world(const Volume& volume);

// The level of cell `cell` under `settings`, exactly as the shader computes it (float).
int sample_level(const SampleLevelGrid& grid, glm::ivec3 cell, const RenderSettings& settings, glm::dvec3 spacing);

}  // namespace strata
