// The one scan of value ranges over boxes (partition/value_ranges.hpp) against the plain definition:
// the least and greatest Volume::normalized over each box, -inf and +inf where a voxel is not finite,
// for every type, overlapping spans, and a volume that holds only a box.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <strata/partition/value_ranges.hpp>

namespace strata {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

template <class T>
void put(Volume& v, std::size_t i, T value) {
  std::memcpy(v.data.data() + i * sizeof(T), &value, sizeof(T));
}

// Random voxels, a third of them the texel 0, a few of a float volume NaN or infinite.
Volume random_volume(VoxelType type, glm::ivec3 dims, std::mt19937& rng) {
  Volume v;
  v.type = type;
  v.dims = dims;
  if (type == VoxelType::float32) v.value_range = {-0.5, 2.0};
  v.data.resize(v.voxel_count() * voxel_size(type));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < v.voxel_count(); ++i) {
    const double x = u(rng) < 0.33 ? 0.0 : u(rng);
    switch (type) {
      case VoxelType::uint8: put(v, i, std::uint8_t(x * 255)); break;
      case VoxelType::int8: put(v, i, std::int8_t(x * 255 - 128)); break;
      case VoxelType::uint16: put(v, i, std::uint16_t(x * 65535)); break;
      case VoxelType::int16: put(v, i, std::int16_t(x * 65535 - 32768)); break;
      case VoxelType::float32: {
        const double odd = u(rng);
        put(v, i, odd < 0.002 ? NAN : odd < 0.004 ? -INFINITY : float(x * 3.0 - 0.5));
        break;
      }
    }
  }
  return v;
}

// The part [lo, hi) of `v` as a volume that holds only that box.
Volume held_box(const Volume& v, glm::ivec3 lo, glm::ivec3 hi) {
  Volume box = v;
  box.data_lo = lo;
  box.data_dims = hi - lo;
  box.data.clear();
  const std::size_t size = voxel_size(v.type);
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) {
        const auto at = v.data.begin() + std::ptrdiff_t(v.index(x, y, z) * size);
        box.data.insert(box.data.end(), at, at + std::ptrdiff_t(size));
      }
  return box;
}

std::vector<VoxelSpan> random_spans(int first, int last, std::mt19937& rng) {
  std::vector<VoxelSpan> spans;
  std::uniform_int_distribution<int> at(first, last);
  for (int n = std::uniform_int_distribution<int>(1, 4)(rng); n > 0; --n) {
    int a = at(rng), b = at(rng);
    spans.push_back({std::min(a, b), std::max(a, b)});
  }
  return spans;
}

// Voxel (x, y, z) is stored as the texel 0: raw 0, or int16's -32768 (uploaded sign-flipped).
bool zero_texel(const Volume& v, int x, int y, int z) {
  const std::size_t at = v.index(std::size_t(x), std::size_t(y), std::size_t(z)) * voxel_size(v.type);
  if (v.type == VoxelType::float32) {
    float f;
    std::memcpy(&f, v.data.data() + at, 4);
    return f == 0.0f;
  }
  std::uint16_t bits = 0;
  std::memcpy(&bits, v.data.data() + at, voxel_size(v.type));
  return bits == (v.type == VoxelType::int16 ? 0x8000u : 0u);
}

void expect_plain_ranges(const Volume& v, const std::array<std::vector<VoxelSpan>, 3>& spans) {
  const BoxValueRanges r = value_ranges(v, spans);
  ASSERT_EQ(r.boxes, glm::ivec3(int(spans[0].size()), int(spans[1].size()), int(spans[2].size())));
  std::size_t b = 0;
  for (VoxelSpan sz : spans[2])
    for (VoxelSpan sy : spans[1])
      for (VoxelSpan sx : spans[0]) {
        double lo = inf, hi = -inf;
        bool zeros = true;
        for (int z = sz.first; z <= sz.last; ++z)
          for (int y = sy.first; y <= sy.last; ++y)
            for (int x = sx.first; x <= sx.last; ++x) {
              const double n = v.normalized(std::size_t(x), std::size_t(y), std::size_t(z));
              lo = std::min(lo, std::isfinite(n) ? n : -inf);
              hi = std::max(hi, std::isfinite(n) ? n : inf);
              zeros = zeros && zero_texel(v, x, y, z);
            }
        EXPECT_EQ(r.lo[b], lo) << "box " << b;
        EXPECT_EQ(r.hi[b], hi) << "box " << b;
        EXPECT_EQ(bool(r.zero[b]), zeros) << "box " << b;
        ++b;
      }
}

TEST(ValueRanges, AreTheLeastAndGreatestNormalizedValueOfEveryBox) {
  std::mt19937 rng(7);
  for (VoxelType type : all_voxel_types)
    for (int trial = 0; trial < 20; ++trial) {
      const glm::ivec3 dims(1 + trial % 9, 1 + trial % 5, 1 + trial % 7);
      const Volume v = random_volume(type, dims, rng);
      expect_plain_ranges(v, {random_spans(0, dims.x - 1, rng), random_spans(0, dims.y - 1, rng),
                              random_spans(0, dims.z - 1, rng)});
      const glm::ivec3 lo = dims / 3, hi = dims;
      expect_plain_ranges(held_box(v, lo, hi), {random_spans(lo.x, hi.x - 1, rng), random_spans(lo.y, hi.y - 1, rng),
                                                random_spans(lo.z, hi.z - 1, rng)});
      const glm::dvec2 all = value_range_over(v, glm::ivec3(0), dims);
      const BoxValueRanges one = value_ranges(v, {{{{0, dims.x - 1}}, {{0, dims.y - 1}}, {{0, dims.z - 1}}}});
      EXPECT_EQ(all, glm::dvec2(one.lo[0], one.hi[0]));
    }
}

TEST(ValueRanges, RefuseSpansOutsideTheHeldVoxels) {
  std::mt19937 rng(3);
  const Volume v = random_volume(VoxelType::uint8, {6, 5, 4}, rng);
  EXPECT_THROW(value_ranges(v, {{{{0, 6}}, {{0, 0}}, {{0, 0}}}}), std::invalid_argument);
  EXPECT_THROW(value_ranges(v, {{{{3, 2}}, {{0, 0}}, {{0, 0}}}}), std::invalid_argument);
  EXPECT_THROW(value_ranges(v, {{{}, {{0, 0}}, {{0, 0}}}}), std::invalid_argument);
  EXPECT_THROW(value_ranges(held_box(v, {2, 0, 0}, {6, 5, 4}), {{{{1, 3}}, {{0, 0}}, {{0, 0}}}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace strata
