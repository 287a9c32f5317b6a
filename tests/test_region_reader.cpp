// Reading part of a volume file by offset (cluster ranks, docs/cluster.md): a box, and the coarse cost
// grid from z-slabs, must agree with reading the whole file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include <strata/composite/all_gather.hpp>
#include <strata/partition/coarse_cost_grid.hpp>
#include <strata/io/coarse_rows_scan.hpp>
#include <strata/composite/in_process_communicator.hpp>
#include <strata/core/scene.hpp>
#include "temp_dir.hpp"
#include <strata/io/region_reader.hpp>
#include <strata/io/volume_file.hpp>

namespace strata {
namespace {

using strata::testing::TempDir;

// Writes `values` (in file order) as big-endian `T` after `header` bytes; returns the description.
template <class T>
VolumeFileInfo write_file(const std::filesystem::path& path, glm::ivec3 dims, const std::vector<T>& values,
                          VoxelType type, std::size_t header) {
  std::ofstream out(path, std::ios::binary);
  out << std::string(header, 'h');
  for (T v : values) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    for (std::size_t i = sizeof(T); i-- > 0;) out.put(char(bytes[i]));  // big-endian on a little-endian host
  }
  out.close();
  VolumeFileInfo info = raw_file_info(path, dims, type);
  info.data.byte_order = ByteOrder::big;
  info.data.stream_start = header;
  info.data.stream_bytes = info.step_bytes();
  return info;
}

std::vector<CoarseRows> scan_in_slabs(const VolumeFileInfo& info, int ranks, std::uint64_t& bytes) {
  std::vector<CoarseRows> shares;
  for (int r = 0; r < ranks; ++r) {
    auto [first, last] = coarse_rows_of(r, ranks, coarse_cells(info.dims.z, kCoarseCellSize));
    shares.push_back(decode_coarse_rows(encode_coarse_rows(scan_coarse_rows(info, kCoarseCellSize, first, last, bytes))));
  }
  return shares;
}

TEST(RegionReader, BoxesOfAFlippedBigEndianFileEqualTheWholeRead) {
  TempDir dir;
  const glm::ivec3 dims(13, 9, 11);
  std::mt19937 rng(7);
  std::vector<std::int16_t> values(std::size_t(dims.x * dims.y * dims.z));
  for (auto& v : values) v = std::int16_t(std::uniform_int_distribution<int>(-32768, 32767)(rng));
  VolumeFileInfo info = write_file(dir / "v.raw", dims, values, VoxelType::int16, 24);
  info.flipped = {true, false, true};
  const Volume whole = read_volume_file(info, std::nullopt);
  ASSERT_TRUE(readable_by_offset(info));
  for (auto [lo, hi] : {std::pair{glm::ivec3(0), dims}, {glm::ivec3(2, 1, 3), glm::ivec3(9, 9, 7)},
                        {glm::ivec3(12, 0, 0), glm::ivec3(13, 1, 11)}}) {
    std::uint64_t bytes = 0;
    const Volume box = read_volume_box(info, lo, hi, std::nullopt, bytes);
    const glm::ivec3 size = hi - lo;
    EXPECT_EQ(bytes, std::uint64_t(size.x * size.y * size.z) * 2);
    EXPECT_EQ(box.dims, dims);
    for (int z = lo.z; z < hi.z; ++z)
      for (int y = lo.y; y < hi.y; ++y)
        for (int x = lo.x; x < hi.x; ++x)
          ASSERT_EQ(box.normalized(x, y, z), whole.normalized(x, y, z)) << x << " " << y << " " << z;
  }
}

TEST(RegionReader, CoarseGridFromSlabsEqualsTheGridOfTheWholeVolume) {
  TempDir dir;
  const glm::ivec3 dims(19, 10, 30);
  std::mt19937 rng(3);
  std::vector<float> values(std::size_t(dims.x * dims.y * dims.z));
  for (auto& v : values) v = std::uniform_real_distribution<float>(-5.0f, 40.0f)(rng);
  for (std::size_t i = 0; i < values.size(); i += 7) values[i] = -999.0f;  // fill voxels
  VolumeFileInfo info = write_file(dir / "f.raw", dims, values, VoxelType::float32, 0);
  info.format = FileFormat::raw_sidecar;  // so the range is the data's own min and max
  info.fill_value = -999.0;
  info.flipped = {false, true, true};
  const Volume whole = read_volume_file(info, std::nullopt);
  const CoarseCostGrid expected = coarse_cost_grid(whole);
  for (int ranks : {1, 3, 5}) {
    SCOPED_TRACE(ranks);
    std::uint64_t bytes = 0;
    const FileCoarseGrid got = assemble_coarse_grid(info, std::nullopt, kCoarseCellSize, scan_in_slabs(info, ranks, bytes));
    EXPECT_EQ(got.value_range, whole.value_range);
    EXPECT_EQ(got.grid.cells, expected.cells);
    EXPECT_EQ(got.grid.lo, expected.lo);
    EXPECT_EQ(got.grid.hi, expected.hi);
    EXPECT_GE(bytes, info.step_bytes());  // slabs share one voxel layer at each seam
  }
}

TEST(RegionReader, ANonFiniteVoxelFailsOnlyItsSlabNamingItsPosition) {
  TempDir dir;
  const glm::ivec3 dims(4, 4, 20);
  std::vector<float> values(std::size_t(dims.x * dims.y * dims.z), 0.5f);
  values[std::size_t((18 * dims.y + 2) * dims.x + 1)] = NAN;
  const VolumeFileInfo info = write_file(dir / "nan.raw", dims, values, VoxelType::float32, 0);
  std::uint64_t bytes = 0;
  EXPECT_NO_THROW(scan_coarse_rows(info, kCoarseCellSize, 0, 1, bytes));
  try {
    scan_coarse_rows(info, kCoarseCellSize, 2, 3, bytes);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.raw: voxel (1, 2, 18) is NaN"), std::string::npos) << e.what();
  }
}

TEST(RegionReader, AllGatherGivesEveryRankEveryShare) {
  InProcessHub hub(4);
  std::vector<std::vector<std::vector<std::byte>>> got(4);
  std::vector<std::jthread> threads;
  for (int r = 0; r < 4; ++r)
    threads.emplace_back([&, r] {
      got[std::size_t(r)] = all_gather(hub.rank(r), std::vector<std::byte>(std::size_t(r), std::byte(r)));
    });
  threads.clear();
  for (int r = 0; r < 4; ++r) {
    ASSERT_EQ(got[std::size_t(r)].size(), 4u);
    for (int from = 0; from < 4; ++from)
      EXPECT_EQ(got[std::size_t(r)][std::size_t(from)], std::vector<std::byte>(std::size_t(from), std::byte(from)));
  }
}

}  // namespace
}  // namespace strata
