#pragma once
// A kd-tree over voxel index space that cuts a volume into bricks of balanced rendering cost: the
// groundwork of sort-last rendering, where each logical device ray casts its own bricks and the
// partial images are composited in visibility order (compositor/visibility_order.hpp).
//
// Cost model. A trilinear sample anywhere in the cell between voxel centres i..i+1 (per axis) takes a
// value within [min, max] of the cell's 8 corner voxels (the volume edge clamps, so the half voxel
// outside the outermost centres belongs to the outermost cell). A cell "can contribute" when the
// transfer function's sigma is not 0 somewhere on that value range. A voxel counts when any of the
// (up to) 8 cells that touch its box can contribute, so a brick (a box of whole voxels) counts the
// cells that straddle its faces too. Its cost is (counting voxels) + empty_voxel_cost * (all voxels):
// traversing empty space is cheap but not free.
#include <cstdint>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"

namespace strata {

struct CoarseCostGrid;  // coarse_cost_grid.hpp

// The weight of a voxel that cannot contribute, relative to 1 for one that can.
inline constexpr double empty_voxel_cost = 0.05;

// Bricks thinner than this many voxels along an axis cost more in ghost layers (2 a side), dispatches
// and partial images than splitting saves: a volume is cut into at most max_bricks(dims) bricks,
// floor(dims / kMinBrickSide) per axis (1 for an axis shorter than that).
inline constexpr int kMinBrickSide = 4;
std::uint64_t max_bricks(glm::ivec3 dims);

// Throws InputError saying what was asked for (`ranks` x `devices` x `bricks_per_device` bricks,
// the terms of the command line) and the most a volume of `dims` allows.
void check_brick_count(glm::ivec3 dims, int ranks, int devices, int bricks_per_device);

struct Brick {
  int id = -1;           // index in BrickPartition::bricks()
  glm::ivec3 lo{0}, hi{0};  // voxel index range [lo, hi), at least one voxel per axis
  double cost = 0.0;     // see the cost model above
  bool empty = false;    // no cell touching the brick's box (faces included) can contribute: every
                         // trilinear sample taken inside the box, faces included, has sigma 0
  int node = -1;         // the leaf of the kd-tree that holds it
};

struct KdNode {
  int axis = -1;  // -1 for a leaf
  int split = 0;  // voxel index plane: children [lo, split) and [split, hi) along axis
  int left = -1, right = -1;
  int brick = -1;  // leaf only
  glm::ivec3 lo{0}, hi{0};
};

class BrickPartition {
 public:
  // Splits `volume` into exactly `brick_count` bricks. A node with n bricks is cut along its longest
  // axis in world units (ties: x, then y, then z) into floor(n/2) bricks [lo, split) and ceil(n/2)
  // bricks [split, hi), at the plane where the cost in front of it best matches floor(n/2)/n of the
  // node's cost. Only when no axis can give both sides enough voxels for those counts (brick_count
  // close to the voxel count) is the nearest feasible count split used. Deterministic. Bricks are
  // numbered in depth-first, left-first order. Linear in the voxel count per tree level.
  // Throws std::invalid_argument if brick_count < 1, brick_count exceeds the voxel count, or the
  // volume's dims or data are inconsistent.
  //
  // `group_size` (a divisor of brick_count) keeps groups of that many bricks in whole subtrees: while
  // a node holds more than one group its cut leaves whole groups on each side (floor/ceil of the group
  // count), so bricks [g * group_size, (g + 1) * group_size) are the leaves of one subtree and therefore
  // consecutive in every visibility order. Sort-last across ranks gives each rank one group, so a rank
  // composites its own bricks first and sends one layer. group_size 1 is the plain build.
  // Throws std::invalid_argument if group_size does not divide brick_count.
  static BrickPartition build(const Volume& volume, const TransferFunction& tf, int brick_count, int group_size = 1);

  // The same build from a coarse cost grid (coarse_cost_grid.hpp) instead of every voxel, for a volume
  // no process holds whole: a voxel counts when a macro cell touching its box can contribute. A
  // brick the voxel build calls non-empty is non-empty here too, so skipping empty bricks stays safe;
  // costs are coarser. With cell_size 1 the grid is exact and the tree equals build(volume, ...).
  // `spacing` is the volume's. Throws std::invalid_argument as build does, or for a malformed grid.
  static BrickPartition build(const CoarseCostGrid& grid, glm::dvec3 spacing, const TransferFunction& tf,
                              int brick_count, int group_size = 1);

  // Each brick judged again as build(volume, ...) judges it, for another transfer function and the
  // same tree: empty when none of its voxels counts. By brick id. `volume` holds every voxel. Throws
  // std::invalid_argument if its dims are not the partition's.
  std::vector<bool> empty_bricks(const Volume& volume, const TransferFunction& tf) const;

  const std::vector<KdNode>& nodes() const { return nodes_; }
  const std::vector<Brick>& bricks() const { return bricks_; }
  int root() const { return 0; }

  // The world-space box of a brick: its voxel faces, box_lo + lo * spacing .. box_lo + hi * spacing.
  // Neighbouring bricks get bit-identical coordinates on their shared plane, and these are the split
  // planes the visibility order uses. Throws std::out_of_range for a bad index.
  std::pair<glm::dvec3, glm::dvec3> world_bounds(int brick, const Volume& volume) const;

  // The brick's voxel range grown by `ghost` layers on every side, clamped to the volume: what a device
  // must hold so that trilinear samples inside the brick's world box (faces included) filter exactly as
  // on the whole volume; one layer suffices for that. A device that also takes samples up to step/2
  // outside its box (if bricks clip segments rather than own samples) needs
  // ceil(0.5 + step / (2 * spacing)) layers per axis, still 1 while step <= spacing. Throws
  // std::out_of_range for a bad index, std::invalid_argument for ghost < 0.
  std::pair<glm::ivec3, glm::ivec3> with_ghosts(int brick, const Volume& volume, int ghost = 1) const;

 private:
  std::vector<KdNode> nodes_;
  std::vector<Brick> bricks_;
  friend class BrickPartitionBuilder;
};

}  // namespace strata
