// BrickPartition: the kd-tree that cuts a volume into bricks of balanced cost for sort-last rendering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <random>
#include <stdexcept>

#include <strata/partition/brick_partition.hpp>
#include <strata/partition/transparency.hpp>
#include <strata/partition/coarse_cost_grid.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/io/scene_file.hpp>

namespace strata {
namespace {

using VoxelFn = std::function<std::uint8_t(int, int, int)>;

Volume make_volume(glm::ivec3 dims, const VoxelFn& value, glm::dvec3 spacing = glm::dvec3(1.0)) {
  Volume volume;
  volume.dims = dims;
  volume.spacing = spacing;
  volume.type = VoxelType::uint8;
  volume.data.resize(volume.voxel_count());
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x)
        volume.data[(std::size_t(z) * dims.y + y) * dims.x + x] = std::byte(value(x, y, z));
  return volume;
}

// Sigma 0 up to v = threshold, rising linearly to 4 at v = 1.
TransferFunction zero_below(double threshold) {
  return TransferFunction({{0.0, glm::dvec3(1.0), 0.0}, {threshold, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 4.0}});
}

// A few random opaque blobs in an otherwise empty volume.
Volume blob_volume(glm::ivec3 dims, unsigned seed, int blobs, glm::dvec3 spacing = glm::dvec3(1.0)) {
  std::mt19937 rng(seed);
  std::vector<glm::dvec4> spheres;
  for (int i = 0; i < blobs; ++i) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    spheres.push_back({u(rng) * dims.x, u(rng) * dims.y, u(rng) * dims.z, 1.0 + 3.0 * u(rng)});
  }
  return make_volume(dims, [&](int x, int y, int z) -> std::uint8_t {
    for (const auto& s : spheres)
      if (glm::length(glm::dvec3(x, y, z) - glm::dvec3(s)) < s.w) return 255;
    return 0;
  }, spacing);
}

Volume sphere_volume(glm::ivec3 dims, glm::dvec3 centre, double radius) {
  return make_volume(dims, [&](int x, int y, int z) -> std::uint8_t {
    return glm::length(glm::dvec3(x, y, z) - centre) < radius ? 255 : 0;
  });
}

// The cost model written out naively, voxel by voxel, for comparison with the builder.
struct BruteCost {
  std::int64_t counting = 0, voxels = 0;
};

BruteCost brute_cost(const Volume& v, const TransferFunction& tf, glm::ivec3 lo, glm::ivec3 hi) {
  const glm::ivec3 cells = glm::max(v.dims - 1, glm::ivec3(1));
  const Transparency transparency(tf);
  auto cell_contributes = [&](glm::ivec3 c) {
    double mn = 1e300, mx = -1e300;
    for (int dz = 0; dz < 2; ++dz)
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          glm::ivec3 p = glm::min(c + glm::ivec3(dx, dy, dz), v.dims - 1);
          double value = v.normalized(std::size_t(p.x), std::size_t(p.y), std::size_t(p.z));
          mn = std::min(mn, value), mx = std::max(mx, value);
        }
    // The GPU interpolates tables, so a cell is transparent only where the one emptiness rule says so.
    return !transparency.transparent(mn, mx);
  };
  BruteCost cost;
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) {
        ++cost.voxels;
        bool counts = false;
        for (int dz = -1; dz <= 0 && !counts; ++dz)
          for (int dy = -1; dy <= 0 && !counts; ++dy)
            for (int dx = -1; dx <= 0 && !counts; ++dx)
              counts = cell_contributes(glm::clamp(glm::ivec3(x + dx, y + dy, z + dz), glm::ivec3(0), cells - 1));
        cost.counting += counts;
      }
  return cost;
}

int leaf_count(const BrickPartition& p, int node) {
  const KdNode& n = p.nodes()[std::size_t(node)];
  return n.axis < 0 ? 1 : leaf_count(p, n.left) + leaf_count(p, n.right);
}

void expect_exact_cover(const BrickPartition& p, const Volume& v, int count) {
  ASSERT_EQ(int(p.bricks().size()), count);
  std::vector<int> hits(v.voxel_count(), 0);
  for (const Brick& b : p.bricks()) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(b.lo[a], 0);
      EXPECT_LT(b.lo[a], b.hi[a]) << "brick " << b.id << " axis " << a;
      EXPECT_LE(b.hi[a], v.dims[a]);
    }
    for (int z = b.lo.z; z < b.hi.z; ++z)
      for (int y = b.lo.y; y < b.hi.y; ++y)
        for (int x = b.lo.x; x < b.hi.x; ++x) ++hits[(std::size_t(z) * v.dims.y + y) * v.dims.x + x];
  }
  EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), std::ptrdiff_t(hits.size())) << count << " bricks";
}

TEST(BrickPartition, CoversEveryVoxelExactlyOnce) {
  const Volume v = blob_volume({37, 20, 11}, 1, 6);
  const TransferFunction tf = zero_below(0.5);
  for (int count : {1, 2, 3, 4, 5, 6, 7, 8, 9, 16}) {
    SCOPED_TRACE(count);
    expect_exact_cover(BrickPartition::build(v, tf, count), v, count);
  }
}

TEST(BrickPartition, TreeIsConsistent) {
  const Volume v = blob_volume({37, 20, 11}, 2, 6, {1.0, 1.5, 0.7});
  const TransferFunction tf = zero_below(0.5);
  for (int count : {1, 2, 3, 5, 7, 9, 16}) {
    SCOPED_TRACE(count);
    const BrickPartition p = BrickPartition::build(v, tf, count);
    const KdNode& root = p.nodes()[std::size_t(p.root())];
    EXPECT_EQ(root.lo, glm::ivec3(0));
    EXPECT_EQ(root.hi, v.dims);
    EXPECT_EQ(leaf_count(p, p.root()), count);
    for (const KdNode& n : p.nodes()) {
      if (n.axis < 0) {
        const Brick& b = p.bricks()[std::size_t(n.brick)];
        EXPECT_EQ(b.lo, n.lo);
        EXPECT_EQ(b.hi, n.hi);
        EXPECT_EQ(&p.nodes()[std::size_t(b.node)], &n);
        continue;
      }
      const KdNode& l = p.nodes()[std::size_t(n.left)];
      const KdNode& r = p.nodes()[std::size_t(n.right)];
      glm::ivec3 l_hi = n.hi, r_lo = n.lo;
      l_hi[n.axis] = n.split;
      r_lo[n.axis] = n.split;
      EXPECT_EQ(l.lo, n.lo);
      EXPECT_EQ(l.hi, l_hi);
      EXPECT_EQ(r.lo, r_lo);
      EXPECT_EQ(r.hi, n.hi);
      const int here = leaf_count(p, n.left) + leaf_count(p, n.right);
      EXPECT_EQ(leaf_count(p, n.left), here / 2) << "floor(n/2) bricks go to the lower side";
    }
    for (std::size_t i = 0; i < p.bricks().size(); ++i) EXPECT_EQ(p.bricks()[i].id, int(i));
  }
}

TEST(BrickPartition, CostsAndEmptinessMatchTheCostModel) {
  const Volume v = blob_volume({37, 20, 11}, 3, 4);
  const TransferFunction tf = zero_below(0.5);
  for (int count : {3, 8, 16}) {
    const BrickPartition p = BrickPartition::build(v, tf, count);
    for (const Brick& b : p.bricks()) {
      const BruteCost brute = brute_cost(v, tf, b.lo, b.hi);
      EXPECT_NEAR(b.cost, double(brute.counting) + empty_voxel_cost * double(brute.voxels), 1e-9);
      EXPECT_EQ(b.empty, brute.counting == 0);
    }
  }
}

// Slice granularity limits the balance: each cut can miss its target by up to half the cost of the
// slice at the plane, and errors compound over the levels. Measured worst case here: 6.8% (7 bricks).
TEST(BrickPartition, BalancesCostOnASparseSphere) {
  const Volume v = sphere_volume({64, 64, 64}, {29.0, 35.0, 31.0}, 18.0);
  const TransferFunction tf = zero_below(0.5);
  for (int count = 2; count <= 9; ++count) {
    const BrickPartition p = BrickPartition::build(v, tf, count);
    double total = 0.0;
    for (const Brick& b : p.bricks()) total += b.cost;
    const double mean = total / count;
    for (const Brick& b : p.bricks()) EXPECT_NEAR(b.cost / mean, 1.0, 0.10) << count << " bricks, brick " << b.id;
  }
}

// Each cut is the best plane: moving it one slice either way (where both sides keep enough voxels)
// does not bring the lower side's cost closer to floor(n/2)/n of the node's.
TEST(BrickPartition, EachCutIsTheBestPlane) {
  const Volume v = sphere_volume({40, 36, 32}, {15.0, 20.0, 14.0}, 11.0);
  const TransferFunction tf = zero_below(0.5);
  auto cost = [&](glm::ivec3 lo, glm::ivec3 hi) {
    const BruteCost c = brute_cost(v, tf, lo, hi);
    return double(c.counting) + empty_voxel_cost * double(c.voxels);
  };
  for (int count : {2, 3, 5, 8}) {
    const BrickPartition p = BrickPartition::build(v, tf, count);
    for (const KdNode& n : p.nodes()) {
      if (n.axis < 0) continue;
      const int bricks = leaf_count(p, n.left) + leaf_count(p, n.right);
      const double target = cost(n.lo, n.hi) * (bricks / 2) / bricks;
      auto error_at = [&](int split) {
        glm::ivec3 hi = n.hi;
        hi[n.axis] = split;
        return std::abs(cost(n.lo, hi) - target);
      };
      const double chosen = error_at(n.split);
      if (n.split - 1 > n.lo[n.axis]) {
        EXPECT_LE(chosen, error_at(n.split - 1));
      }
      if (n.split + 1 < n.hi[n.axis]) {
        EXPECT_LE(chosen, error_at(n.split + 1));
      }
    }
  }
}

TEST(BrickPartition, DetectsEmptyBricksAndTheyAreTransparent) {
  // One blob in the lower half along x; the upper half (x >= 20) is value 0, where sigma is 0. The
  // blob is small enough that the empty space's traversal cost alone fills several bricks.
  const Volume v = sphere_volume({40, 24, 24}, {8.0, 11.0, 13.0}, 3.5);
  const TransferFunction tf = zero_below(0.5);
  const BrickPartition p = BrickPartition::build(v, tf, 8);
  int empty = 0;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const Brick& b : p.bricks()) {
    if (b.lo.x >= 20) {
      EXPECT_TRUE(b.empty) << "brick " << b.id;
    }
    EXPECT_EQ(b.empty, brute_cost(v, tf, b.lo, b.hi).counting == 0) << "brick " << b.id;
    if (!b.empty) continue;
    ++empty;
    EXPECT_NEAR(b.cost, empty_voxel_cost * double((b.hi.x - b.lo.x) * (b.hi.y - b.lo.y) * (b.hi.z - b.lo.z)), 1e-9);
    auto [lo, hi] = p.world_bounds(b.id, v);
    for (int i = 0; i < 2000; ++i) {  // the sampler itself, faces and corners included
      glm::dvec3 t(u(rng), u(rng), u(rng));
      if (i < 8) t = glm::dvec3(i & 1, (i >> 1) & 1, (i >> 2) & 1);
      EXPECT_EQ(tf.evaluate(sample_trilinear(v, lo + t * (hi - lo))).w, 0.0);
    }
  }
  EXPECT_GE(empty, 2);
}

TEST(BrickPartition, CellsStraddlingAFaceMakeABrickNonEmpty) {
  // Only voxel slice x = 10 is non-zero; the cut falls at 10, so the lower brick's own voxels are all
  // 0, yet samples inside its box within half a voxel of the face interpolate towards slice 10.
  const Volume v = make_volume({20, 2, 2}, [](int x, int, int) -> std::uint8_t { return x == 10 ? 255 : 0; });
  const TransferFunction tf = zero_below(0.1);
  const BrickPartition p = BrickPartition::build(v, tf, 2);
  const KdNode& root = p.nodes()[std::size_t(p.root())];
  ASSERT_EQ(root.axis, 0);
  ASSERT_EQ(root.split, 10);
  const Brick& lower = p.bricks()[0];
  ASSERT_EQ(lower.hi.x, 10);
  EXPECT_FALSE(lower.empty);
  EXPECT_FALSE(p.bricks()[1].empty);
  auto [lo, hi] = p.world_bounds(0, v);
  EXPECT_GT(tf.evaluate(sample_trilinear(v, {hi.x - 0.01, 0.0, 0.0})).w, 0.0);
}

TEST(BrickPartition, WithGhostsAddsOneLayerInsideAndClampsAtTheBoundary) {
  const Volume v = make_volume({16, 8, 8}, [](int, int, int) -> std::uint8_t { return 255; });
  const TransferFunction tf = zero_below(0.5);
  const BrickPartition two = BrickPartition::build(v, tf, 2);
  ASSERT_EQ(two.bricks()[0].hi, glm::ivec3(8, 8, 8));
  EXPECT_EQ(two.with_ghosts(0, v), std::make_pair(glm::ivec3(0), glm::ivec3(9, 8, 8)));
  EXPECT_EQ(two.with_ghosts(1, v), std::make_pair(glm::ivec3(7, 0, 0), glm::ivec3(16, 8, 8)));
  EXPECT_EQ(two.with_ghosts(1, v, 3), std::make_pair(glm::ivec3(5, 0, 0), glm::ivec3(16, 8, 8)));
  EXPECT_EQ(two.with_ghosts(1, v, 0), std::make_pair(glm::ivec3(8, 0, 0), glm::ivec3(16, 8, 8)));
  EXPECT_THROW(two.with_ghosts(0, v, -1), std::invalid_argument);
  EXPECT_THROW(two.with_ghosts(2, v), std::out_of_range);
  const BrickPartition many = BrickPartition::build(v, tf, 9);
  for (const Brick& b : many.bricks()) {
    auto [lo, hi] = many.with_ghosts(b.id, v);
    EXPECT_EQ(lo, glm::max(b.lo - 1, glm::ivec3(0)));
    EXPECT_EQ(hi, glm::min(b.hi + 1, v.dims));
  }
}

TEST(BrickPartition, WorldBoundsAreVoxelFacesSharedToTheBit) {
  const Volume v = blob_volume({37, 20, 11}, 5, 6, {0.3, 1.7, 0.9});
  const BrickPartition p = BrickPartition::build(v, zero_below(0.5), 9);
  double volume_sum = 0.0;
  for (const Brick& b : p.bricks()) {
    auto [lo, hi] = p.world_bounds(b.id, v);
    for (int a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(lo[a], v.box_lo()[a] + b.lo[a] * v.spacing[a]);
      if (b.lo[a] == 0) {
        EXPECT_EQ(lo[a], v.box_lo()[a]);
      }
      if (b.hi[a] == v.dims[a]) {
        EXPECT_EQ(hi[a], v.box_hi()[a]);
      }
    }
    volume_sum += (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z);
    for (const Brick& c : p.bricks()) {  // a shared face has one coordinate
      auto [clo, chi] = p.world_bounds(c.id, v);
      for (int a = 0; a < 3; ++a) {
        if (b.hi[a] == c.lo[a]) {
          EXPECT_EQ(hi[a], clo[a]);
        }
      }
    }
  }
  const glm::dvec3 e = v.extent();
  EXPECT_NEAR(volume_sum, e.x * e.y * e.z, 1e-9 * e.x * e.y * e.z);
}

TEST(BrickPartition, MaxSigmaInFindsInteriorControlPoints) {
  const TransferFunction tf({{0.2, glm::dvec3(1.0), 0.0}, {0.4, glm::dvec3(1.0), 0.0}, {0.5, glm::dvec3(1.0), 2.0},
                             {0.6, glm::dvec3(1.0), 0.0}, {0.9, glm::dvec3(1.0), 1.0}});
  EXPECT_EQ(max_sigma_in(tf, 0.45, 0.55), 2.0);
  EXPECT_EQ(max_sigma_in(tf, 0.55, 0.45), 2.0);
  EXPECT_EQ(max_sigma_in(tf, 0.0, 0.4), 0.0);
  EXPECT_EQ(max_sigma_in(tf, -1.0, 0.1), 0.0);
  EXPECT_NEAR(max_sigma_in(tf, 0.41, 0.42), 0.4, 1e-12);
  EXPECT_EQ(max_sigma_in(tf, 0.6, 0.6), 0.0);
  EXPECT_DOUBLE_EQ(max_sigma_in(tf, 0.6, 0.75), 0.5);
  EXPECT_EQ(max_sigma_in(tf, 0.95, 2.0), 1.0);
  EXPECT_EQ(max_sigma_in(tf, -INFINITY, INFINITY), 2.0);
}

TEST(BrickPartition, IsolatedZerosOfSigmaAndNonFiniteValues) {
  // Sigma touches 0 only at v = 0.5. The GPU's table interpolates between texels on both sides of
  // 0.5, where sigma is not 0, so not even a region of exactly 0.5 is empty.
  const TransferFunction v_shape({{0.0, glm::dvec3(1.0), 1.0}, {0.5, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 1.0}});
  Volume f;
  f.dims = {8, 2, 2};
  f.type = VoxelType::float32;
  auto fill = [&](const std::function<float(int)>& value) {
    std::vector<float> values(32);
    for (int i = 0; i < 32; ++i) values[std::size_t(i)] = value(i % 8);
    const auto* bytes = reinterpret_cast<const std::byte*>(values.data());
    f.data.assign(bytes, bytes + values.size() * sizeof(float));
  };
  fill([](int) { return 0.5f; });
  BrickPartition p = BrickPartition::build(f, v_shape, 3);
  for (const Brick& b : p.bricks()) EXPECT_FALSE(b.empty) << b.id;
  // A NaN voxel interpolates to NaN, which the transfer function maps to an end point; the builder
  // does not rely on which and counts the cells around it, even where every other value is transparent.
  fill([](int x) { return x == 7 ? NAN : 0.0f; });
  p = BrickPartition::build(f, zero_below(0.5), 3);
  for (const Brick& b : p.bricks()) EXPECT_EQ(b.empty, b.hi.x <= 6) << b.id;
}

TEST(BrickPartition, SplitsDownToSingleVoxels) {
  // 3x3x1 into 9 cannot start with a 4 | 5 cut (planes give 3 | 6), so the count split adapts.
  for (glm::ivec3 dims : {glm::ivec3(3, 3, 1), glm::ivec3(5, 1, 1), glm::ivec3(2, 3, 2)}) {
    const Volume v = make_volume(dims, [](int x, int y, int) -> std::uint8_t { return std::uint8_t(40 * x + 20 * y); });
    const int count = dims.x * dims.y * dims.z;
    const BrickPartition p = BrickPartition::build(v, zero_below(0.5), count);
    expect_exact_cover(p, v, count);
  }
}

TEST(BrickPartition, RejectsBadInput) {
  const Volume v = make_volume({2, 2, 2}, [](int, int, int) -> std::uint8_t { return 0; });
  EXPECT_THROW(BrickPartition::build(v, zero_below(0.5), 0), std::invalid_argument);
  EXPECT_THROW(BrickPartition::build(v, zero_below(0.5), 9), std::invalid_argument);
  EXPECT_NO_THROW(BrickPartition::build(v, zero_below(0.5), 8));
  Volume short_data = v;
  short_data.data.pop_back();
  EXPECT_THROW(BrickPartition::build(short_data, zero_below(0.5), 1), std::invalid_argument);
}


// The coarse-grid build (cluster ranks, docs/cluster.md): macro cells of 1 trilinear cell are the
// voxel model itself, so the tree must be the same, brick for brick.
TEST(BrickPartitionFromCoarseGrid, CellSizeOneGivesTheVoxelTree) {
  const Volume v = blob_volume({37, 20, 11}, 3, 6, {1.0, 1.5, 0.7});
  const TransferFunction tf = zero_below(0.5);
  const CoarseCostGrid grid = coarse_cost_grid(v, 1);
  for (auto [count, group] : {std::pair{1, 1}, {5, 1}, {8, 2}, {12, 4}, {16, 1}}) {
    SCOPED_TRACE(count);
    const BrickPartition fine = BrickPartition::build(v, tf, count, group);
    const BrickPartition coarse = BrickPartition::build(grid, v.spacing, tf, count, group);
    ASSERT_EQ(coarse.bricks().size(), fine.bricks().size());
    for (std::size_t i = 0; i < fine.bricks().size(); ++i) {
      EXPECT_EQ(coarse.bricks()[i].lo, fine.bricks()[i].lo);
      EXPECT_EQ(coarse.bricks()[i].hi, fine.bricks()[i].hi);
      EXPECT_EQ(coarse.bricks()[i].empty, fine.bricks()[i].empty);
      EXPECT_EQ(coarse.bricks()[i].cost, fine.bricks()[i].cost);
    }
  }
}

// Skipping a brick the coarse grid calls empty must never lose anything: no trilinear cell touching
// it can contribute (the voxel cost model, brute force).
TEST(BrickPartitionFromCoarseGrid, EmptyBricksAreEmptyForEveryVoxel) {
  const TransferFunction tf = zero_below(0.5);
  int empties = 0;
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const Volume v = blob_volume({41, 29, 23}, seed, 4);
    for (int cell_size : {2, 3, 8}) {
      const CoarseCostGrid grid = coarse_cost_grid(v, cell_size);
      for (int count : {4, 9, 16}) {
        SCOPED_TRACE(::testing::Message() << "seed " << seed << ", cells of " << cell_size << ", " << count);
        const BrickPartition p = BrickPartition::build(grid, v.spacing, tf, count);
        expect_exact_cover(p, v, count);
        for (const Brick& b : p.bricks()) {
          const BruteCost cost = brute_cost(v, tf, b.lo, b.hi);
          if (b.empty) {
            EXPECT_EQ(cost.counting, 0) << "brick " << b.id;
          }
          empties += b.empty;
        }
      }
    }
  }
  EXPECT_GT(empties, 0) << "the blobs leave room for empty bricks; the test must see some";
}

TEST(BrickPartitionFromCoarseGrid, SameInputSameTreeAndRanksKeepWholeSubtrees) {
  const Volume v = blob_volume({40, 36, 28}, 5, 5);
  const TransferFunction tf = zero_below(0.4);
  const BrickPartition a = BrickPartition::build(coarse_cost_grid(v), v.spacing, tf, 12, 3);
  const BrickPartition b = BrickPartition::build(coarse_cost_grid(v), v.spacing, tf, 12, 3);
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  for (std::size_t i = 0; i < a.nodes().size(); ++i) {
    EXPECT_EQ(a.nodes()[i].axis, b.nodes()[i].axis);
    EXPECT_EQ(a.nodes()[i].split, b.nodes()[i].split);
    EXPECT_EQ(a.nodes()[i].lo, b.nodes()[i].lo);
    EXPECT_EQ(a.nodes()[i].hi, b.nodes()[i].hi);
  }
  // Each group of 3 consecutive bricks tiles one box (a subtree): a rank reads one box.
  for (int g = 0; g < 4; ++g) {
    glm::ivec3 lo(1 << 30), hi(-1);
    std::int64_t voxels = 0;
    for (int id = 3 * g; id < 3 * g + 3; ++id) {
      const Brick& brick = a.bricks()[std::size_t(id)];
      lo = glm::min(lo, brick.lo), hi = glm::max(hi, brick.hi);
      voxels += std::int64_t(brick.hi.x - brick.lo.x) * (brick.hi.y - brick.lo.y) * (brick.hi.z - brick.lo.z);
    }
    EXPECT_EQ(voxels, std::int64_t(hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z)) << "group " << g;
  }
}

TEST(BrickPartitionFromCoarseGrid, RejectsAGridOfOtherDims) {
  const Volume v = blob_volume({20, 20, 20}, 1, 2);
  CoarseCostGrid grid = coarse_cost_grid(v);
  grid.volume_dims.x = 40;
  EXPECT_THROW(BrickPartition::build(grid, v.spacing, zero_below(0.5), 4), std::invalid_argument);
  EXPECT_THROW(BrickPartition::build(coarse_cost_grid(v), v.spacing, zero_below(0.5), 4, 3), std::invalid_argument);
}

TEST(BrickCount, AtMostFourVoxelsASidePerAxis) {
  EXPECT_EQ(max_bricks({16, 16, 16}), 64u);
  EXPECT_EQ(max_bricks({1, 1, 1}), 1u);
  EXPECT_EQ(max_bricks({7, 3, 4096}), 1024u);  // 1 x 1 x 1024: the short axes are not cut
  EXPECT_EQ(max_bricks({65536, 65536, 65536}), 16384ull * 16384ull * 16384ull);
  EXPECT_NO_THROW(check_brick_count({16, 16, 16}, 1, 64, 1));
  EXPECT_NO_THROW(check_brick_count({16, 16, 16}, 4, 4, 4));
  EXPECT_THROW(check_brick_count({16, 16, 16}, 4, 4, 5), InputError);
  EXPECT_THROW(check_brick_count({1, 1, 1}, 1, 7, 1), InputError);
}

}  // namespace
}  // namespace strata

namespace strata {
namespace {

// A kept partition judged for another transfer function (Renderer::set_transfer_function) says of
// each brick what the voxel build says, and both agree with the naive cell-by-cell count.
TEST(BrickPartition, EmptyBricksForAnotherTransferFunctionAreTheBuildsJudgement) {
  const TransferFunction high({{0.0, glm::dvec3(0.0), 0.0}, {0.7, glm::dvec3(0.0), 0.0}, {1.0, glm::dvec3(1.0), 5.0}});
  const TransferFunction low({{0.0, glm::dvec3(1.0), 2.0}, {0.2, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(0.0), 0.0}});
  for (unsigned seed : {3u, 7u, 11u})
    for (glm::ivec3 dims : {glm::ivec3(37, 20, 11), glm::ivec3(24, 1, 9), glm::ivec3(16, 16, 16)}) {
      const Volume v = blob_volume(dims, seed, 2);
      const BrickPartition kept = BrickPartition::build(v, high, 12);
      for (const TransferFunction* tf : {&high, &low}) {
        const std::vector<bool> judged = kept.empty_bricks(v, *tf);
        const BrickPartition built = BrickPartition::build(v, *tf, 12);
        for (const Brick& b : kept.bricks())
          EXPECT_EQ(judged[std::size_t(b.id)], brute_cost(v, *tf, b.lo, b.hi).counting == 0)
              << "seed " << seed << ", brick " << b.id;
        if (tf == &high)
          for (const Brick& b : built.bricks()) EXPECT_EQ(judged[std::size_t(b.id)], b.empty) << "brick " << b.id;
      }
    }
}

}  // namespace
}  // namespace strata
