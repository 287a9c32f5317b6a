// Volumes over the application's memory (borrow_volume): no copy is made, every CPU reader of voxels
// sees exactly what it sees on the same voxels owned, and bad arguments are refused in one line.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_files.hpp"
#include "test_scenes.hpp"

#include <strata/core/volume.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/io/volume_sequence.hpp>
#include <strata/partition/brick_partition.hpp>
#include <strata/partition/macro_cells.hpp>
#include <strata/reference/reference_renderer.hpp>

namespace strata {
namespace {

using testing::error_of;

Volume borrowed_copy_of(const Volume& owned) {
  return borrow_volume(owned.data.data(), owned.dims, owned.type, owned.spacing, owned.value_range);
}

TEST(BorrowedVolume, RefersToTheCallersMemoryWithoutCopying) {
  std::vector<std::uint16_t> voxels(6 * 5 * 4);
  for (std::size_t i = 0; i < voxels.size(); ++i) voxels[i] = std::uint16_t(1000 * i);
  Volume volume = borrow_volume(voxels.data(), {6, 5, 4}, VoxelType::uint16, {1.0, 2.0, 0.5});
  EXPECT_TRUE(volume.borrows());
  EXPECT_TRUE(volume.data.empty());
  EXPECT_EQ(static_cast<const void*>(volume.voxels().data()), static_cast<const void*>(voxels.data()));
  EXPECT_EQ(volume.voxels().size(), voxels.size() * 2);
  EXPECT_EQ(volume.normalized(3, 2, 1), (3 + 6 * (2 + 5 * 1)) * 1000 / 65535.0);
  const Volume copy = volume;  // copies the reference
  EXPECT_TRUE(copy.data.empty());
  EXPECT_EQ(copy.voxels().data(), volume.voxels().data());
  const VolumeSequence sequence(volume);
  EXPECT_EQ(sequence.load(0)->voxels().data(), volume.voxels().data());
}

// The reference renderer, the partition and the macro cells read borrowed voxels as they read owned
// ones: the same images and decisions, bit for bit.
TEST(BorrowedVolume, EveryCpuReaderSeesTheSameVoxelsAsOwned) {
  for (VoxelType type : all_voxel_types) {
    Scene scene = testing::marschner_lobb_scene(20, 24);
    scene.volume.type = type;
    const Volume owned = make_volume(scene);
    const Volume borrowed = borrowed_copy_of(owned);
    const CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
    const Image a = render_reference(owned, scene.transfer_function, rays, scene.width, scene.height, scene.render);
    const Image b = render_reference(borrowed, scene.transfer_function, rays, scene.width, scene.height, scene.render);
    EXPECT_TRUE(bit_identical(a, b)) << to_string(type);
    const BrickPartition pa = BrickPartition::build(owned, scene.transfer_function, 5);
    const BrickPartition pb = BrickPartition::build(borrowed, scene.transfer_function, 5);
    for (std::size_t i = 0; i < pa.bricks().size(); ++i) {
      EXPECT_EQ(pa.bricks()[i].lo, pb.bricks()[i].lo) << to_string(type);
      EXPECT_EQ(pa.bricks()[i].cost, pb.bricks()[i].cost) << to_string(type);
    }
    const BrickRegion region = brick_region(owned, {3, 4, 5}, {17, 12, 20});
    EXPECT_EQ(macro_cell_ranges(owned, region).lo, macro_cell_ranges(borrowed, region).lo) << to_string(type);
  }
}

TEST(BorrowedVolume, RefusesBadArgumentsInOneLineNamingTheProblem) {
  std::vector<float> voxels(4 * 4 * 4, 0.25f);
  const float* p = voxels.data();
  auto refusal = [](auto&& borrow) {
    std::string message = error_of([&] { borrow(); });
    EXPECT_EQ(message.rfind("borrow_volume: ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  };
  auto f32 = [&](const void* at, glm::ivec3 dims, glm::dvec3 spacing = glm::dvec3(1.0), glm::dvec2 range = {0, 1}) {
    return refusal([=] { borrow_volume(at, dims, VoxelType::float32, spacing, range); });
  };
  EXPECT_NE(f32(nullptr, {4, 4, 4}).find("null"), std::string::npos);
  EXPECT_NE(f32(p, {4, 0, 4}).find("dims 4x0x4 must each be in [1, 65536]"), std::string::npos);
  EXPECT_NE(f32(p, {65537, 1, 1}).find("must each be in [1, 65536]"), std::string::npos);
  EXPECT_NE(f32(p, {4096, 4096, 512}).find("more than the 16 GiB limit"), std::string::npos);
  const std::byte* misaligned = reinterpret_cast<const std::byte*>(p) + 2;
  EXPECT_NE(f32(misaligned, {2, 2, 2}).find("not aligned to 4 bytes"), std::string::npos);
  EXPECT_NE(f32(p, {4, 4, 4}, {1.0, 0.0, 1.0}).find("spacing [1, 0, 1]"), std::string::npos);
  EXPECT_NE(f32(p, {4, 4, 4}, {1.0, NAN, 1.0}).find("spacing [1, nan, 1]"), std::string::npos);
  EXPECT_NE(f32(p, {4, 4, 4}, glm::dvec3(1.0), {2.0, 2.0}).find("value range [2, 2] needs finite lo < hi"),
            std::string::npos);
  EXPECT_NE(f32(p, {4, 4, 4}, glm::dvec3(1.0), {0.0, INFINITY}).find("needs finite lo < hi"), std::string::npos);
  EXPECT_NE(f32(p, {4, 4, 4}, glm::dvec3(1.0), {0.0, 1e-40}).find("cannot be mapped to [0, 1] in float"),
            std::string::npos);
  std::string integer_range = refusal([&] {
    borrow_volume(p, {4, 4, 4}, VoxelType::uint8, glm::dvec3(1.0), {0.0, 2.0});
  });
  EXPECT_NE(integer_range.find("only float32 takes a range"), std::string::npos) << integer_range;
}

// Strata refuses non-finite voxels where they come in, as the file readers do (volume.hpp's rule).
TEST(BorrowedVolume, RefusesNonFiniteFloatVoxelsNamingTheirPosition) {
  std::vector<float> voxels(5 * 4 * 3, 0.5f);
  voxels[2 + 5 * (1 + 4 * 2)] = std::numeric_limits<float>::quiet_NaN();
  auto borrow = [&] { borrow_volume(voxels.data(), {5, 4, 3}, VoxelType::float32, glm::dvec3(1.0)); };
  EXPECT_EQ(error_of(borrow), "borrow_volume: voxel (2, 1, 2) is NaN; Strata rejects non-finite voxels");
  voxels[2 + 5 * (1 + 4 * 2)] = 0.5f;
  voxels[4] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(error_of(borrow), "borrow_volume: voxel (4, 0, 0) is -Inf; Strata rejects non-finite voxels");
  voxels[4] = 0.5f;
  EXPECT_NO_THROW(borrow());
  // The same bits as integers are values like any other.
  std::vector<std::uint16_t> integers(8, 0xffff);
  EXPECT_NO_THROW(borrow_volume(integers.data(), {2, 2, 2}, VoxelType::uint16, glm::dvec3(1.0)));
}

}  // namespace
}  // namespace strata
