// The macro-cell grid of empty-space skipping: ranges against a brute force over each cell's voxels,
// and the classification's promises (zero cells exact, other ranges widened by a table texel).
#include <chrono>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include <strata/partition/macro_cells.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/core/transfer_function.hpp>

namespace strata {
namespace {

Volume random_volume(glm::ivec3 dims, uint32_t seed) {
  Volume v;
  v.dims = dims;
  v.type = VoxelType::uint16;
  v.data.resize(std::size_t(dims.x) * dims.y * dims.z * 2);
  for (std::size_t i = 0; i < v.data.size() / 2; ++i) {
    seed = seed * 1664525u + 1013904223u;
    uint16_t x = uint16_t(seed >> 16);
    std::memcpy(v.data.data() + 2 * i, &x, 2);
  }
  return v;
}

TEST(MacroCells, RangesCoverEveryVoxelASampleInTheCellReads) {
  Volume volume = random_volume({21, 13, 18}, 7u);
  BrickRegion region = brick_region(volume, {3, 0, 5}, {17, 13, 18}, 2);
  MacroCellGrid grid = macro_cell_ranges(volume, region);
  glm::ivec3 size = region.resident_hi - region.resident_lo;
  ASSERT_EQ(grid.cells, glm::ivec3(3, 2, 2));  // 18 x 13 x 15 resident voxels
  for (int cz = 0; cz < grid.cells.z; ++cz)
    for (int cy = 0; cy < grid.cells.y; ++cy)
      for (int cx = 0; cx < grid.cells.x; ++cx) {
        glm::ivec3 c(cx, cy, cz);
        double lo = 2.0, hi = -1.0;
        glm::ivec3 first = glm::max(c * kMacroCellSize - 2, glm::ivec3(0));  // the B-spline's reach
        glm::ivec3 last = glm::min((c + 1) * kMacroCellSize + 1, size - 1);
        for (int z = first.z; z <= last.z; ++z)
          for (int y = first.y; y <= last.y; ++y)
            for (int x = first.x; x <= last.x; ++x) {
              glm::ivec3 g = region.resident_lo + glm::ivec3(x, y, z);
              uint16_t raw;
              std::memcpy(&raw, volume.voxels().data() + 2 * volume.index(g.x, g.y, g.z), 2);
              lo = std::min(lo, volume.value_map()(raw));
              hi = std::max(hi, volume.value_map()(raw));
            }
        std::size_t i = (std::size_t(cz) * grid.cells.y + cy) * grid.cells.x + cx;
        EXPECT_EQ(grid.lo[i], lo);
        EXPECT_EQ(grid.hi[i], hi);
      }
}

// One value map (Volume::value_map): the cells' ranges and Volume::normalized, which the partition
// and the tests read, give a voxel the same v to the bit. They were written apart, as raw / 255 in one
// and raw * (1 / 255) in the other, (raw - lo) / width against raw * scale + offset for float.
TEST(MacroCells, MapValuesAsTheVolumeDoes) {
  struct Case {
    VoxelType type;
    double raw;
  };
  for (Case c : {Case{VoxelType::uint8, 77}, Case{VoxelType::uint16, 40001}, Case{VoxelType::int16, -12345},
                 Case{VoxelType::float32, 0.1}, Case{VoxelType::float32, 3.7}}) {
    Volume volume;
    volume.dims = {9, 9, 9};
    volume.type = c.type;
    volume.value_range = {-3.0, 4.9};
    volume.data.resize(volume.voxel_count() * voxel_size(c.type));
    for (std::size_t i = 0; i < volume.voxel_count(); ++i) {
      auto put = [&](auto value) { std::memcpy(volume.data.data() + i * sizeof value, &value, sizeof value); };
      switch (c.type) {
        case VoxelType::uint8: put(std::uint8_t(c.raw)); break;
        case VoxelType::int8: put(std::int8_t(c.raw)); break;
        case VoxelType::uint16: put(std::uint16_t(c.raw)); break;
        case VoxelType::int16: put(std::int16_t(c.raw)); break;
        case VoxelType::float32: put(float(c.raw)); break;
      }
    }
    MacroCellGrid grid = macro_cell_ranges(volume, whole_volume_region(volume));
    const double v = volume.normalized(0);
    EXPECT_EQ(v, volume.value_map()(c.type == VoxelType::float32 ? double(float(c.raw)) : c.raw)) << c.raw;
    for (std::size_t i = 0; i < grid.lo.size(); ++i) {
      EXPECT_EQ(grid.lo[i], v) << to_string(c.type) << " " << c.raw;
      EXPECT_EQ(grid.hi[i], v) << to_string(c.type) << " " << c.raw;
    }
  }
}

TEST(MacroCells, ZeroCellsAreExactOtherRangesWidenedByATexel) {
  TransferFunction rising({{0.0, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 5.0}});  // sigma > 0 above 0
  TransferFunction gap({{0.0, glm::dvec3(1.0), 0.0}, {0.5, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 5.0}});
  const Transparency rising_rule(rising), gap_rule(gap);
  MacroCellGrid grid{{4, 1, 1}, {0.0, 0.0, 0.49, 0.4999}, {0.0, 1e-9, 0.49, 0.4999}, {1, 0, 0, 0}, 0.0f};
  EXPECT_EQ(classify_macro_cells(grid, rising_rule), (std::vector<std::uint8_t>{0, 255, 255, 255}));
  // 0.4999 lies within a texel of 0.5, where the gap's sigma starts to rise: not empty.
  EXPECT_EQ(classify_macro_cells(grid, gap_rule), (std::vector<std::uint8_t>{0, 0, 0, 255}));
  // The pre-integration table is coarser (1/1023): 0.499 is within two of its texels of 0.5, so that
  // cell is empty for point samples only.
  grid.lo[2] = grid.hi[2] = 0.499;
  EXPECT_EQ(classify_macro_cells(grid, gap_rule),
            (std::vector<std::uint8_t>{0, 0, kEmptyForPointSamples, 255}));
}

TEST(MacroCells, CostOfA256CubedVolume) {
  Volume volume = random_volume({256, 256, 256}, 3u);
  auto start = std::chrono::steady_clock::now();
  MacroCellGrid grid = macro_cell_ranges(volume, whole_volume_region(volume));
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("macro cells of 256^3 uint16: %.1f ms\n", ms);
  EXPECT_EQ(grid.cells, glm::ivec3(32));
}

}  // namespace
}  // namespace strata
