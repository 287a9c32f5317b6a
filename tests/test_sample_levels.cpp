// Adaptive sampling's level rule (partition/sample_levels.hpp) and the nested lattice's walk
// (optics.h): the levels a cell gets, and that the segments tile the chord and do not depend on
// where a brick begins its march.
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <strata/core/errors.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/partition/sample_levels.hpp>
#include <strata/shaders/optics.h>

namespace strata {
namespace {

Volume float_volume(glm::ivec3 dims, auto value) {
  Volume volume;
  volume.dims = dims;
  volume.spacing = glm::dvec3(1.0);
  volume.type = VoxelType::float32;
  std::vector<float> voxels;
  for (int z = 0; z < dims.z; ++z)
    for (int y = 0; y < dims.y; ++y)
      for (int x = 0; x < dims.x; ++x) voxels.push_back(float(value(x, y, z)));
  volume.data.resize(voxels.size() * sizeof(float));
  std::memcpy(volume.data.data(), voxels.data(), volume.data.size());
  return volume;
}

RenderSettings adaptive_settings(double step) {
  RenderSettings settings;
  settings.step = step;
  settings.max_level = 3;
  return settings;
}

TEST(SampleLevels, ConstantCellsGetTheMaxLevel) {
  Volume volume = float_volume({20, 17, 9}, [](int, int, int) { return 0.7; });
  TransferFunction tf({{0.0, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 500.0}});  // dense: sigma 350
  SampleLevelGrid grid = sample_level_grid(volume, tf);
  EXPECT_EQ(grid.cells, glm::ivec3(3, 3, 2));
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) EXPECT_EQ(sample_level(grid, {x, y, z}, adaptive_settings(0.5), volume.spacing), 3);
}

// A ramp along x through a transfer function flat but for a steep rise at 0.5: the cells whose
// (dilated) values reach the rise get level 0, those far from it the max level.
TEST(SampleLevels, SteepTransferFunctionGetsLevelZero) {
  Volume volume = float_volume({64, 8, 8}, [](int x, int, int) { return double(x) / 63.0; });
  TransferFunction tf({{0.0, glm::dvec3(0.5), 0.1}, {0.5, glm::dvec3(0.5), 0.1}, {0.52, glm::dvec3(1.0), 60.0},
                       {1.0, glm::dvec3(1.0), 60.0}});
  SampleLevelGrid grid = sample_level_grid(volume, tf);
  RenderSettings settings = adaptive_settings(0.5);
  // Cell 4 holds x 32 .. 39, values 0.51 .. 0.62; cell 0 (0 .. 0.14 with its neighbour) is flat and thin.
  EXPECT_EQ(sample_level(grid, {4, 0, 0}, settings, volume.spacing), 0);
  EXPECT_EQ(sample_level(grid, {3, 0, 0}, settings, volume.spacing), 0);
  EXPECT_EQ(sample_level(grid, {0, 0, 0}, settings, volume.spacing), 3);
  // Beyond the rise sigma is 60: flat, but step 2^L sigma must stay <= 1, and 2 * 0.5 * 60 > 1.
  EXPECT_EQ(sample_level(grid, {7, 0, 0}, settings, volume.spacing), 0);
  // A looser tolerance never lowers a level.
  RenderSettings loose = settings;
  loose.level_tolerance = 10.0;
  for (int x = 0; x < 8; ++x)
    EXPECT_GE(sample_level(grid, {x, 0, 0}, loose, volume.spacing), sample_level(grid, {x, 0, 0}, settings, volume.spacing));
}

TEST(SampleLevels, LevelCapKeepsSegmentsWithinHalfACell) {
  glm::dvec3 spacing(1.0);
  EXPECT_EQ(effective_max_level(adaptive_settings(0.5), spacing), 3);
  EXPECT_EQ(effective_max_level(adaptive_settings(1.0), spacing), 3);   // 4 * 1 <= 4
  EXPECT_EQ(effective_max_level(adaptive_settings(1.5), spacing), 2);
  EXPECT_EQ(effective_max_level(adaptive_settings(2.0), spacing), 2);
  EXPECT_EQ(effective_max_level(adaptive_settings(4.0), spacing), 1);
  EXPECT_EQ(effective_max_level(adaptive_settings(4.5), spacing), 0);
  RenderSettings off;
  EXPECT_EQ(effective_max_level(off, spacing), 0);
}

TEST(SampleLevels, SettingsProblems) {
  RenderSettings settings = adaptive_settings(0.5);
  EXPECT_TRUE(adaptive_settings_problem(settings).empty());
  settings.max_level = 4;
  EXPECT_NE(adaptive_settings_problem(settings).find("render.max_level"), std::string::npos);
  settings.max_level = 2;
  settings.preintegration = true;
  EXPECT_NE(adaptive_settings_problem(settings).find("preintegration"), std::string::npos);
  settings.preintegration = false;
  settings.level_tolerance = 0.0;
  EXPECT_NE(adaptive_settings_problem(settings).find("render.level_tolerance"), std::string::npos);
}

TEST(SampleLevels, PartialVolumeIsRefused) {
  Volume volume = float_volume({8, 8, 8}, [](int, int, int) { return 0.5; });
  volume.dims = {16, 8, 8};
  volume.data_dims = {8, 8, 8};
  TransferFunction tf({{0.0, glm::dvec3(1.0), 0.0}, {1.0, glm::dvec3(1.0), 1.0}});
  EXPECT_THROW(sample_level_grid(volume, tf), InputError);
}

// The walk of the nested lattice along one ray, in float as the shader runs it: cells are intervals
// of t (monotone along the ray), each with a level. Returns per sample (k, start, end).
struct Segment {
  float k, start, end;
};

struct RayCells {
  std::vector<float> bounds;  // cell i is [bounds[i - 1], bounds[i])
  std::vector<float> levels;
  float t_enter, t_exit, step;
  int cell(float k) const {
    float t = shared::lattice_sample_t(k, step, t_enter, t_exit);
    int c = 0;
    while (c < int(bounds.size()) && t >= bounds[std::size_t(c)]) ++c;
    return c;
  }
};

std::vector<Segment> walk(const RayCells& r, float k_begin) {
  const float k_end = shared::lattice_index_of(r.t_exit, r.step);
  std::vector<Segment> out;
  float start = r.t_enter;
  for (float k = k_begin; k <= k_end;) {
    int cell = r.cell(k);
    float level = r.levels[std::size_t(cell)];
    if (shared::adaptive_member(k, level, k_end)) {
      float end = glm::clamp(shared::adaptive_segment_end(k, level, r.step), start, r.t_exit);
      out.push_back({k, start, end});
      start = end;
    }
    float next = k + 1.0f;
    for (float stride = 2.0f; stride <= shared::adaptive_stride(level); stride *= 2.0f) {
      float c = shared::adaptive_jump_target(k, stride, k_end);
      if (r.cell(c - 1.0f) == cell) next = std::max(next, c);
    }
    k = next;
  }
  return out;
}

RayCells random_ray(std::mt19937& rng) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  RayCells r;
  r.step = 0.01f + 0.05f * unit(rng);
  r.t_enter = 1.0f + 3.0f * unit(rng);
  r.t_exit = r.t_enter + 2.0f + 6.0f * unit(rng);
  for (float t = r.t_enter; t < r.t_exit;) {  // cells 0.05 .. 0.6 long, some thin (a corner clipped)
    t += unit(rng) < 0.2f ? 0.02f * unit(rng) : 0.05f + 0.55f * unit(rng);
    r.bounds.push_back(t);
  }
  for (std::size_t i = 0; i <= r.bounds.size(); ++i) r.levels.push_back(float(int(unit(rng) * 4.0f) % 4));
  return r;
}

// Consecutive segments share their ends, the first starts at t_enter, the last ends at t_exit (so
// the lengths sum to the chord), every multiple of 8 is a sample, and a march begun
// STRATA_ADAPTIVE_BACKOFF points before any point reproduces every segment from that point on, bit
// for bit: what lets a brick begin there.
TEST(NestedLattice, SegmentsTileTheChordAndBricksAgree) {
  std::mt19937 rng(7);
  int late_mismatches = 0;
  for (int trial = 0; trial < 300; ++trial) {
    RayCells r = random_ray(rng);
    const float k_first = shared::lattice_index_of(r.t_enter, r.step);
    const float k_end = shared::lattice_index_of(r.t_exit, r.step);
    std::vector<Segment> all = walk(r, k_first);
    ASSERT_FALSE(all.empty());
    EXPECT_EQ(all.front().start, r.t_enter);
    EXPECT_EQ(all.back().end, r.t_exit);
    EXPECT_EQ(all.back().k, k_end);
    double length = 0.0;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (i > 0) EXPECT_EQ(all[i].start, all[i - 1].end);
      EXPECT_LE(all[i].start, all[i].end);
      length += double(all[i].end) - double(all[i].start);
    }
    EXPECT_NEAR(length, double(r.t_exit) - double(r.t_enter), 1e-5);
    std::size_t next = 0;
    for (float k = k_first; k <= k_end; k += 1.0f)
      if (std::fmod(k, 8.0f) == 0.0f) {
        while (next < all.size() && all[next].k < k) ++next;
        ASSERT_LT(next, all.size());
        EXPECT_EQ(all[next].k, k);
      }
    for (float a = k_first; a <= k_end; a += 1.0f) {
      for (float backoff : {float(STRATA_ADAPTIVE_BACKOFF), 1.0f}) {
        std::vector<Segment> part = walk(r, std::max(k_first, a - backoff));
        std::size_t i = 0, j = 0;
        while (i < all.size() && all[i].k < a) ++i;
        while (j < part.size() && part[j].k < a) ++j;
        bool same = all.size() - i == part.size() - j;
        for (; same && i < all.size(); ++i, ++j)
          same = all[i].k == part[j].k && all[i].start == part[j].start && all[i].end == part[j].end;
        if (backoff == float(STRATA_ADAPTIVE_BACKOFF)) EXPECT_TRUE(same) << "trial " << trial << " point " << a;
        else late_mismatches += same ? 0 : 1;
      }
    }
  }
  // Beginning only one point early (as the fixed lattice does) is not enough: the check above bites.
  EXPECT_GT(late_mismatches, 0);
}

}  // namespace
}  // namespace strata
