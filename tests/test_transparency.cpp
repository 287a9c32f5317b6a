// The one emptiness rule (transparency.hpp): a range it calls transparent holds only values whose
// lookups read texels of sigma 0, in the point table and in the pre-integrated one, and its users
// (each step's brick test and the macro cells) agree, on random transfer functions.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include <strata/partition/brick_emptiness.hpp>
#include <strata/partition/macro_cells.hpp>
#include <strata/core/preintegration.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/partition/transparency.hpp>

namespace strata {
namespace {

// Sharp transparent gaps and edges anywhere, as hand-made transfer functions have them.
TransferFunction random_transfer_function(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<ControlPoint> points;
  double v = 0.0;
  while (v < 1.0) {
    points.push_back({v, glm::dvec3(0.5), unit(rng) < 0.5 ? 0.0 : 10.0 * unit(rng)});
    v += std::pow(10.0, -1.0 - 3.0 * unit(rng));  // gaps of 1e-4 to 0.1: below and above a texel
  }
  return TransferFunction(points);
}

// The texels a lookup of v reads in an n-texel table, with the shader's float operations.
std::pair<int, int> texels_read(double v, int n) {
  float x = std::clamp(float(v), 0.0f, 1.0f) * float(n - 1);
  int i = std::min(int(x), n - 2);
  return {i, x - float(i) == 0.0f ? i : i + 1};
}

TEST(Transparency, ATransparentRangeReadsOnlyTexelsOfSigmaZero) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int m = kPreintegrationTableSize;
  int transparent_points = 0, transparent_segments = 0;
  for (int f = 0; f < 40; ++f) {
    TransferFunction tf = random_transfer_function(rng);
    const Transparency rule(tf);
    const int n = transfer_table_size(tf);
    const std::vector<glm::vec4> table = tf.table(n);
    for (int r = 0; r < 200; ++r) {
      double lo = unit(rng), hi = lo + std::pow(10.0, -4.0 * unit(rng)) * unit(rng);
      std::uniform_real_distribution<double> in(lo, hi);
      if (rule.points_transparent(lo, hi)) {
        ++transparent_points;
        for (int s = 0; s < 40; ++s) {
          auto [i, j] = texels_read(s == 0 ? lo : s == 1 ? hi : in(rng), n);
          ASSERT_EQ(table[std::size_t(i)].w, 0.0f) << "range " << lo << " " << hi;
          ASSERT_EQ(table[std::size_t(j)].w, 0.0f) << "range " << lo << " " << hi;
        }
      }
      if (rule.segments_transparent(lo, hi)) {
        ++transparent_segments;
        for (int s = 0; s < 10; ++s) {
          auto [a0, a1] = texels_read(in(rng), m);
          auto [b0, b1] = texels_read(s == 0 ? hi : in(rng), m);
          for (int a : {a0, a1})
            for (int b : {b0, b1})
              ASSERT_EQ(preintegrated(tf, double(a) / (m - 1), double(b) / (m - 1)).w, 0.0)
                  << "range " << lo << " " << hi << ", texels " << a << " " << b;
        }
      }
    }
  }
  EXPECT_GT(transparent_points, 1000) << "the random ranges exercise the rule";
  EXPECT_GT(transparent_segments, 1000);
}

Volume plateau_volume(glm::ivec3 dims, std::mt19937& rng) {
  Volume v;
  v.dims = dims;
  v.type = VoxelType::uint8;
  v.data.resize(std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z));
  std::uniform_int_distribution<int> value(0, 255), corner(0, dims.x - 1);
  std::fill(v.data.begin(), v.data.end(), std::byte(value(rng)));
  for (int k = 0; k < 3; ++k) {  // a few boxes of other values
    glm::ivec3 lo(corner(rng), corner(rng), corner(rng));
    std::byte b{std::uint8_t(value(rng))};
    for (int z = lo.z; z < std::min(lo.z + 5, dims.z); ++z)
      for (int y = lo.y; y < std::min(lo.y + 5, dims.y); ++y)
        for (int x = lo.x; x < std::min(lo.x + 5, dims.x); ++x) v.data[v.index(x, y, z)] = b;
  }
  return v;
}

// The per-step brick test is the coarse one: where it calls a box empty, every macro cell in the box
// is empty too, for both pipelines; otherwise a time-varying brick would be skipped where the same
// brick, resident, would be sampled.
TEST(Transparency, EachStepsBrickTestAndTheMacroCellsAgree) {
  std::mt19937 rng(5);
  int empty_boxes = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Volume volume = plateau_volume({20, 20, 20}, rng);
    TransferFunction tf = random_transfer_function(rng);
    const Transparency rule(tf);
    std::uniform_int_distribution<int> at(0, 12);
    glm::ivec3 lo(at(rng), at(rng), at(rng));
    BrickRegion region = brick_region(volume, lo, lo + 8);
    if (!step_brick_empty(volume, rule, region)) continue;
    ++empty_boxes;
    for (std::uint8_t cell : classify_macro_cells(macro_cell_ranges(volume, region), rule))
      ASSERT_EQ(cell, 0) << "trial " << trial;
  }
  EXPECT_GT(empty_boxes, 20);
}

}  // namespace
}  // namespace strata
