#include "strata/partition/brick_partition.hpp"

#include "strata/partition/coarse_cost_grid.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/transparency.hpp"
#include "strata/partition/value_ranges.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace strata {

std::uint64_t max_bricks(glm::ivec3 dims) {
  std::uint64_t most = 1;
  for (int a = 0; a < 3; ++a) most *= std::uint64_t(std::max(1, dims[a] / kMinBrickSide));
  return most;
}

void check_brick_count(glm::ivec3 dims, int ranks, int devices, int bricks_per_device) {
  const std::uint64_t asked = std::uint64_t(ranks) * std::uint64_t(devices) * std::uint64_t(bricks_per_device);
  if (asked <= max_bricks(dims)) return;
  std::string what = (ranks > 1 ? std::to_string(ranks) + " ranks x " : "") + std::to_string(devices) +
                     " device(s) x " + std::to_string(bricks_per_device) + " brick(s) per device = " +
                     std::to_string(asked) + " bricks";
  throw InputError(what + ": a " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                   std::to_string(dims.z) + " volume makes at most " + std::to_string(max_bricks(dims)) +
                   " (bricks of at least " + std::to_string(kMinBrickSide) +
                   " voxels a side); use fewer devices or bricks per device");
}

namespace {

std::size_t voxel_index(glm::ivec3 dims, int x, int y, int z) {
  return (std::size_t(z) * std::size_t(dims.y) + std::size_t(y)) * std::size_t(dims.x) + std::size_t(x);
}

// Per-axis cell bookkeeping: cell i spans voxel centres i and i + 1, except along an axis one voxel
// thick, whose single cell has both corners at voxel 0 (the clamped sampler sees a constant there).
int cell_count(int n) { return std::max(n - 1, 1); }
int upper_corner(int i, int n) { return std::min(i + 1, n - 1); }

// The trilinear cells along an axis of n voxels as the voxel spans whose values they interpolate.
std::vector<VoxelSpan> cell_spans(int n) {
  std::vector<VoxelSpan> spans;
  for (int i = 0; i < cell_count(n); ++i) spans.push_back({i, upper_corner(i, n)});
  return spans;
}

// 1 for each voxel that some cell touching its box can contribute through, else 0. Each cell is
// classified once and scattered onto the up to 8 voxels it touches. Cells are scanned a few slabs
// at a time (a slab lies between voxel slices k and k + 1): slabs share slices, which a chunk scans
// once, and only a chunk's ranges are held. A value that is not finite makes its cells' range
// everything (value_ranges): the sampler would interpolate it into NaN or infinity, which the
// transfer function clamps to its first or last point.
std::vector<std::uint8_t> counting_voxels(const Volume& volume, const Transparency& transparent) {
  constexpr int chunk = 8;
  const glm::ivec3 d = volume.dims;
  const int cx = cell_count(d.x), cy = cell_count(d.y), cz = cell_count(d.z);
  std::vector<std::uint8_t> flags(volume.voxel_count(), 0);
  std::array<std::vector<VoxelSpan>, 3> spans{cell_spans(d.x), cell_spans(d.y), {}};
  const std::vector<VoxelSpan> slabs = cell_spans(d.z);
  for (int k0 = 0; k0 < cz; k0 += chunk) {
    spans[2].assign(slabs.begin() + k0, slabs.begin() + std::min(k0 + chunk, cz));
    const BoxValueRanges cells = value_ranges(volume, spans);
    std::size_t c = 0;
    for (const VoxelSpan& k : spans[2])
      for (int j = 0; j < cy; ++j)
        for (int i = 0; i < cx; ++i, ++c) {
          if (transparent.transparent(cells.lo[c], cells.hi[c])) continue;
          for (int z : {k.first, k.last})
            for (int y : {j, upper_corner(j, d.y)})
              for (int x : {i, upper_corner(i, d.x)}) flags[voxel_index(d, x, y, z)] = 1;
        }
  }
  return flags;
}

// Which voxels count, as the builder asks: per-slice counts over a box.
class CountingVoxels {
 public:
  virtual ~CountingVoxels() = default;
  // counts[s] = counting voxels of box [lo, hi) in slice lo[axis] + s along `axis`.
  virtual std::vector<std::int64_t> slice_counts(glm::ivec3 lo, glm::ivec3 hi, int axis) const = 0;
};

// Every voxel's flag (counting_voxels).
class VoxelFlags final : public CountingVoxels {
 public:
  VoxelFlags(glm::ivec3 dims, std::vector<std::uint8_t> flags) : dims_(dims), flags_(std::move(flags)) {}

  std::vector<std::int64_t> slice_counts(glm::ivec3 lo, glm::ivec3 hi, int axis) const override {
    std::vector<std::int64_t> slices(std::size_t(hi[axis] - lo[axis]), 0);
    for (int z = lo.z; z < hi.z; ++z) {
      for (int y = lo.y; y < hi.y; ++y) {
        const std::uint8_t* row = flags_.data() + voxel_index(dims_, 0, y, z);
        if (axis == 0) {
          for (int x = lo.x; x < hi.x; ++x) slices[std::size_t(x - lo.x)] += row[x];
        } else {
          std::int64_t sum = 0;
          for (int x = lo.x; x < hi.x; ++x) sum += row[x];
          slices[std::size_t(axis == 1 ? y - lo.y : z - lo.z)] += sum;
        }
      }
    }
    return slices;
  }

 private:
  glm::ivec3 dims_;
  std::vector<std::uint8_t> flags_;
};

// Flags from a coarse grid. Along each axis, voxels that touch the same (one or two) macro cells form
// a segment, and a voxel's flag depends only on its segments, so counts are sums over segment boxes:
// memory and time follow the macro-cell count, not the voxel count.
class CoarseFlags final : public CountingVoxels {
 public:
  CoarseFlags(const CoarseCostGrid& grid, const Transparency& transparent) {
    for (int a = 0; a < 3; ++a) segments_[a] = axis_segments(grid.volume_dims[a], grid.cell_size, grid.cells[a]);
    std::vector<std::uint8_t> contributes(grid.lo.size());
    for (std::size_t c = 0; c < grid.lo.size(); ++c)
      contributes[c] = grid.lo[c] > grid.hi[c] ? 0 : !transparent.transparent(grid.lo[c], grid.hi[c]);
    const auto& [sx, sy, sz] = segments_;
    flags_.resize(sx.size() * sy.size() * sz.size());
    std::size_t n = 0;
    for (const Segment& z : sz)
      for (const Segment& y : sy)
        for (const Segment& x : sx) {
          std::uint8_t any = 0;
          for (int cz : {z.cells[0], z.cells[1]})
            for (int cy : {y.cells[0], y.cells[1]})
              for (int cx : {x.cells[0], x.cells[1]}) any |= contributes[grid.index(cx, cy, cz)];
          flags_[n++] = any;
        }
  }

  std::vector<std::int64_t> slice_counts(glm::ivec3 lo, glm::ivec3 hi, int axis) const override {
    const auto& [sx, sy, sz] = segments_;
    // Counting voxels per segment along `axis`, per voxel of that segment's slices.
    std::vector<std::int64_t> per_slice(segments_[axis].size(), 0);
    std::size_t n = 0;
    for (std::size_t k = 0; k < sz.size(); ++k)
      for (std::size_t j = 0; j < sy.size(); ++j)
        for (std::size_t i = 0; i < sx.size(); ++i, ++n) {
          if (!flags_[n]) continue;
          const std::array<std::int64_t, 3> len{overlap(sx[i], lo.x, hi.x), overlap(sy[j], lo.y, hi.y),
                                                overlap(sz[k], lo.z, hi.z)};
          if (len[0] == 0 || len[1] == 0 || len[2] == 0) continue;
          const std::size_t along = axis == 0 ? i : axis == 1 ? j : k;
          per_slice[along] += len[0] * len[1] * len[2] / len[std::size_t(axis)];
        }
    std::vector<std::int64_t> slices(std::size_t(hi[axis] - lo[axis]), 0);
    for (std::size_t s = 0; s < segments_[axis].size(); ++s) {
      const Segment& seg = segments_[axis][s];
      for (int t = std::max(seg.first, lo[axis]); t < std::min(seg.end, hi[axis]); ++t)
        slices[std::size_t(t - lo[axis])] = per_slice[s];
    }
    return slices;
  }

 private:
  struct Segment {
    int first = 0, end = 0;    // voxels [first, end)
    std::array<int, 2> cells;  // the macro cells they touch (equal when one)
  };

  // A voxel's box touches trilinear cells i - 1 and i (clamped); those lie in these macro cells.
  static std::vector<Segment> axis_segments(int voxels, int cell_size, int cells) {
    std::vector<Segment> out;
    const int last_cell = cell_count(voxels) - 1;
    for (int v = 0; v < voxels; ++v) {
      std::array<int, 2> touch{std::min(std::max(v - 1, 0), last_cell) / cell_size,
                               std::min(v, last_cell) / cell_size};
      touch[0] = std::min(touch[0], cells - 1), touch[1] = std::min(touch[1], cells - 1);
      if (!out.empty() && out.back().cells == touch) {
        out.back().end = v + 1;
      } else {
        out.push_back({v, v + 1, touch});
      }
    }
    return out;
  }

  static std::int64_t overlap(const Segment& s, int lo, int hi) {
    return std::max(0, std::min(s.end, hi) - std::max(s.first, lo));
  }

  std::array<std::vector<Segment>, 3> segments_;
  std::vector<std::uint8_t> flags_;  // per segment box, x fastest
};

std::int64_t box_voxels(glm::ivec3 lo, glm::ivec3 hi) {
  return std::int64_t(hi.x - lo.x) * std::int64_t(hi.y - lo.y) * std::int64_t(hi.z - lo.z);
}

std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return (a + b - 1) / b; }

void check_volume(const Volume& volume, int brick_count) {
  const std::uint64_t bytes = volume_bytes(volume.dims, volume.type);
  if (bytes == 0 || volume.voxels().size() != bytes)
    throw std::invalid_argument("BrickPartition::build: volume dims and data size disagree");
  if (brick_count < 1 || std::uint64_t(brick_count) > volume.voxel_count())
    throw std::invalid_argument("BrickPartition::build: brick_count must be in [1, voxel count], got " +
                                std::to_string(brick_count));
}

}  // namespace

// Builds the tree depth first over the voxel flags; a friend so that it can fill the partition.
class BrickPartitionBuilder {
 public:
  BrickPartitionBuilder(glm::ivec3 dims, glm::dvec3 spacing, const CountingVoxels& counting, BrickPartition& out,
                        int group_size)
      : dims_(dims), spacing_(spacing), counting_(counting), out_(out), group_size_(group_size) {}

  void run(int brick_count) {
    const glm::ivec3 zero(0);
    std::int64_t flagged = 0;
    for (std::int64_t n : counting_.slice_counts(zero, dims_, 2)) flagged += n;
    build_node(zero, dims_, brick_count, flagged);
  }

 private:
  struct Cut {
    int axis = -1;
    int left_count = 0;
  };

  int build_node(glm::ivec3 lo, glm::ivec3 hi, int n, std::int64_t flagged) {
    const int index = int(out_.nodes_.size());
    KdNode node;
    node.lo = lo;
    node.hi = hi;
    out_.nodes_.push_back(node);
    if (n == 1) return make_leaf(index, flagged);
    const Cut cut = choose_cut(lo, hi, n);
    const std::vector<std::int64_t> prefix = flagged_prefix(lo, hi, cut.axis);
    const int split = best_plane(lo, hi, cut, n, prefix, flagged);
    const std::int64_t left_flagged = prefix[std::size_t(split - lo[cut.axis])];
    glm::ivec3 left_hi = hi, right_lo = lo;
    left_hi[cut.axis] = split;
    right_lo[cut.axis] = split;
    const int left = build_node(lo, left_hi, cut.left_count, left_flagged);
    const int right = build_node(right_lo, hi, n - cut.left_count, flagged - left_flagged);
    KdNode& done = out_.nodes_[std::size_t(index)];  // not held across the recursion: the vector grows
    done.axis = cut.axis;
    done.split = split;
    done.left = left;
    done.right = right;
    return index;
  }

  int make_leaf(int index, std::int64_t flagged) {
    KdNode& node = out_.nodes_[std::size_t(index)];
    Brick brick;
    brick.id = int(out_.bricks_.size());
    brick.lo = node.lo;
    brick.hi = node.hi;
    brick.cost = double(flagged) + empty_voxel_cost * double(box_voxels(node.lo, node.hi));
    brick.empty = flagged == 0;
    brick.node = index;
    node.brick = brick.id;
    out_.bricks_.push_back(brick);
    return index;
  }

  // Longest world extent first, so bricks stay compact on screen; the count split is floor/ceil unless
  // geometry forbids it. With nl = min(cross-section, n - 1) any axis at least 2 voxels long is
  // feasible, so the search always ends.
  Cut choose_cut(glm::ivec3 lo, glm::ivec3 hi, int n) const {
    // Above one group the counts move in whole groups, so no group straddles a cut.
    const int unit = n > group_size_ ? group_size_ : 1;
    const int units = n / unit;
    std::array<int, 3> axes{0, 1, 2};
    std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) {
      return double(hi[a] - lo[a]) * spacing_[a] > double(hi[b] - lo[b]) * spacing_[b];
    });
    for (int delta = 0; delta < units; ++delta) {
      for (int axis : axes) {
        for (int left_units : {units / 2 - delta, units / 2 + delta}) {
          const int left_count = left_units * unit;
          if (left_count >= 1 && left_count < n && feasible(lo, hi, axis, left_count, n)) return {axis, left_count};
        }
      }
    }
    // Unreachable while n <= voxel count for group_size 1; whole groups can fail on a tiny volume.
    throw std::invalid_argument("BrickPartition: no cut leaves whole groups of " + std::to_string(group_size_) +
                                " bricks on both sides of a " + std::to_string(box_voxels(lo, hi)) + "-voxel node");
  }

  static std::int64_t cross_section(glm::ivec3 lo, glm::ivec3 hi, int axis) {
    return box_voxels(lo, hi) / (hi[axis] - lo[axis]);
  }

  // The planes that leave each side enough voxels for its bricks: [first, last].
  static std::pair<int, int> plane_range(glm::ivec3 lo, glm::ivec3 hi, int axis, int left_count, int n) {
    const std::int64_t area = cross_section(lo, hi, axis);
    return {lo[axis] + int(ceil_div(left_count, area)), hi[axis] - int(ceil_div(n - left_count, area))};
  }

  static bool feasible(glm::ivec3 lo, glm::ivec3 hi, int axis, int left_count, int n) {
    auto [first, last] = plane_range(lo, hi, axis, left_count, n);
    return first <= last;
  }

  // prefix[s] = counting voxels in slices lo[axis] .. lo[axis] + s - 1 of the node.
  std::vector<std::int64_t> flagged_prefix(glm::ivec3 lo, glm::ivec3 hi, int axis) const {
    const std::vector<std::int64_t> slices = counting_.slice_counts(lo, hi, axis);
    std::vector<std::int64_t> prefix(slices.size() + 1, 0);
    for (std::size_t s = 0; s < slices.size(); ++s) prefix[s + 1] = prefix[s] + slices[s];
    return prefix;
  }

  // Counts are integers and the epsilon term is linear in the plane, so the cost in front of a plane is
  // exact up to one rounding; ties go to the lower plane, keeping the build deterministic.
  int best_plane(glm::ivec3 lo, glm::ivec3 hi, Cut cut, int n, const std::vector<std::int64_t>& prefix,
                 std::int64_t flagged) const {
    const double area = double(cross_section(lo, hi, cut.axis));
    const double total = double(flagged) + empty_voxel_cost * area * double(hi[cut.axis] - lo[cut.axis]);
    const double target = total * double(cut.left_count) / double(n);
    auto [first, last] = plane_range(lo, hi, cut.axis, cut.left_count, n);
    int best = first;
    double best_error = std::numeric_limits<double>::infinity();
    for (int s = first; s <= last; ++s) {
      const int slices = s - lo[cut.axis];
      const double in_front = double(prefix[std::size_t(slices)]) + empty_voxel_cost * area * double(slices);
      const double error = std::abs(in_front - target);
      if (error < best_error) best = s, best_error = error;
    }
    return best;
  }

  glm::ivec3 dims_;
  glm::dvec3 spacing_;
  const CountingVoxels& counting_;
  BrickPartition& out_;
  int group_size_ = 1;
};

BrickPartition BrickPartition::build(const Volume& volume, const TransferFunction& tf, int brick_count,
                                     int group_size) {
  check_volume(volume, brick_count);
  if (group_size < 1 || brick_count % group_size != 0)
    throw std::invalid_argument("BrickPartition::build: group_size " + std::to_string(group_size) +
                                " does not divide brick_count " + std::to_string(brick_count));
  BrickPartition partition;
  const VoxelFlags flags(volume.dims, counting_voxels(volume, Transparency(tf)));
  BrickPartitionBuilder(volume.dims, volume.spacing, flags, partition, group_size).run(brick_count);
  return partition;
}

namespace {

// Whether any trilinear cell with a corner in voxels [lo, hi) can contribute: exactly when some voxel
// of the box counts (counting_voxels), found without flagging the whole volume. The cells are those
// from lo - 1 to hi - 1 along each axis, clamped; scanned a few slabs at a time, stopping at the first.
bool box_counts(const Volume& volume, const Transparency& transparent, glm::ivec3 lo, glm::ivec3 hi) {
  constexpr int chunk = 4;
  const glm::ivec3 d = volume.dims;
  std::array<std::vector<VoxelSpan>, 3> spans;
  std::array<std::pair<int, int>, 3> cells;
  for (int a = 0; a < 3; ++a) {
    cells[a] = {std::max(lo[a] - 1, 0), std::min(hi[a] - 1, cell_count(d[a]) - 1)};
    if (a < 2) {
      const std::vector<VoxelSpan> all = cell_spans(d[a]);
      spans[a].assign(all.begin() + cells[a].first, all.begin() + cells[a].second + 1);
    }
  }
  const std::vector<VoxelSpan> slabs = cell_spans(d.z);
  for (int k0 = cells[2].first; k0 <= cells[2].second; k0 += chunk) {
    spans[2].assign(slabs.begin() + k0, slabs.begin() + std::min(k0 + chunk, cells[2].second + 1));
    const BoxValueRanges ranges = value_ranges(volume, spans);
    for (std::size_t c = 0; c < ranges.lo.size(); ++c)
      if (!transparent.transparent(ranges.lo[c], ranges.hi[c])) return true;
  }
  return false;
}

}  // namespace

std::vector<bool> BrickPartition::empty_bricks(const Volume& volume, const TransferFunction& tf) const {
  if (nodes_.empty() || volume.dims != nodes_.front().hi || volume.held_dims() != volume.dims)
    throw std::invalid_argument("BrickPartition::empty_bricks: the volume is not the partition's, held whole");
  const Transparency transparent(tf);
  std::vector<bool> empty;
  for (const Brick& brick : bricks_) empty.push_back(!box_counts(volume, transparent, brick.lo, brick.hi));
  return empty;
}

BrickPartition BrickPartition::build(const CoarseCostGrid& grid, glm::dvec3 spacing, const TransferFunction& tf,
                                     int brick_count, int group_size) {
  const glm::ivec3 d = grid.volume_dims;
  const std::uint64_t voxels = volume_bytes(d, VoxelType::uint8);
  const glm::ivec3 cells(coarse_cells(d.x, grid.cell_size), coarse_cells(d.y, grid.cell_size),
                         coarse_cells(d.z, grid.cell_size));
  if (voxels == 0 || grid.cell_size < 1 || grid.cells != cells ||
      grid.lo.size() != std::size_t(cells.x) * std::size_t(cells.y) * std::size_t(cells.z) ||
      grid.hi.size() != grid.lo.size())
    throw std::invalid_argument("BrickPartition::build: the coarse grid does not match its volume dims");
  if (brick_count < 1 || std::uint64_t(brick_count) > voxels)
    throw std::invalid_argument("BrickPartition::build: brick_count must be in [1, voxel count], got " +
                                std::to_string(brick_count));
  if (group_size < 1 || brick_count % group_size != 0)
    throw std::invalid_argument("BrickPartition::build: group_size " + std::to_string(group_size) +
                                " does not divide brick_count " + std::to_string(brick_count));
  BrickPartition partition;
  const CoarseFlags flags(grid, Transparency(tf));
  BrickPartitionBuilder(d, spacing, flags, partition, group_size).run(brick_count);
  return partition;
}

std::pair<glm::dvec3, glm::dvec3> BrickPartition::world_bounds(int brick, const Volume& volume) const {
  const Brick& b = bricks_.at(std::size_t(brick));
  // The same expression for every brick, so shared faces agree to the bit.
  return {volume.box_lo() + glm::dvec3(b.lo) * volume.spacing, volume.box_lo() + glm::dvec3(b.hi) * volume.spacing};
}

std::pair<glm::ivec3, glm::ivec3> BrickPartition::with_ghosts(int brick, const Volume& volume, int ghost) const {
  if (ghost < 0) throw std::invalid_argument("BrickPartition::with_ghosts: ghost must be >= 0");
  const Brick& b = bricks_.at(std::size_t(brick));
  return {glm::max(b.lo - ghost, glm::ivec3(0)), glm::min(b.hi + ghost, volume.dims)};
}

}  // namespace strata
