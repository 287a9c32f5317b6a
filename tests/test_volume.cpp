#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include "test_files.hpp"

#include <strata/core/scene.hpp>
#include <strata/core/volume.hpp>
#include <strata/core/volume_generators.hpp>
#include <strata/io/scene_file.hpp>

namespace strata {
namespace {

namespace fs = std::filesystem;

using testing::TempDir;
using testing::error_of;

// Writes values little-endian, byte by byte, whatever the host order.
template <class T>
fs::path write_raw(const fs::path& file, const std::vector<T>& values) {
  std::ofstream out(file, std::ios::binary);
  for (T v : values) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
    out.write(reinterpret_cast<const char*>(bytes), sizeof(T));
  }
  return file;
}

TEST(Volume, VoxelSizesAndNames) {
  EXPECT_EQ(voxel_size(VoxelType::uint8), 1u);
  EXPECT_EQ(voxel_size(VoxelType::uint16), 2u);
  EXPECT_EQ(voxel_size(VoxelType::int16), 2u);
  EXPECT_EQ(voxel_size(VoxelType::float32), 4u);
  EXPECT_EQ(to_string(VoxelType::uint8), "uint8");
  EXPECT_EQ(to_string(VoxelType::uint16), "uint16");
  EXPECT_EQ(to_string(VoxelType::int16), "int16");
  EXPECT_EQ(to_string(VoxelType::float32), "float32");
}

TEST(Volume, VolumeBytes) {
  EXPECT_EQ(volume_bytes({2, 3, 4}, VoxelType::uint16), 48u);
  EXPECT_EQ(volume_bytes({65536, 65536, 65536}, VoxelType::float32), std::uint64_t(1) << 50);
  EXPECT_EQ(volume_bytes({0, 3, 4}, VoxelType::uint8), 0u);
  EXPECT_EQ(volume_bytes({65537, 1, 1}, VoxelType::uint8), 0u);
}

TEST(Volume, VoxelCountAndBox) {
  Volume v;
  v.dims = {4, 2, 8};
  v.spacing = {0.5, 1.0, 0.25};
  EXPECT_EQ(v.voxel_count(), 64u);
  EXPECT_EQ(v.extent(), glm::dvec3(2.0, 2.0, 2.0));
  EXPECT_EQ(v.box_lo(), glm::dvec3(-1.0));
  EXPECT_EQ(v.box_hi(), glm::dvec3(1.0));
}

TEST(Volume, TextureScaleOffset) {
  Volume v;
  EXPECT_EQ(v.texture_value_scale_offset(), glm::dvec2(1.0, 0.0));
  v.type = VoxelType::int16;
  EXPECT_EQ(v.texture_value_scale_offset(), glm::dvec2(1.0, 0.0));
  v.type = VoxelType::float32;
  v.value_range = {-2.0, 6.0};
  glm::dvec2 so = v.texture_value_scale_offset();
  EXPECT_DOUBLE_EQ(so.x, 0.125);
  EXPECT_DOUBLE_EQ(so.y, 0.25);
  EXPECT_DOUBLE_EQ(-2.0 * so.x + so.y, 0.0);
  EXPECT_DOUBLE_EQ(6.0 * so.x + so.y, 1.0);
}

// A raw file read as a scene names it (the volume file loader; no header).
Volume read_raw_volume(const fs::path& file, glm::ivec3 dims, VoxelType type, std::optional<glm::dvec2> range,
                       glm::dvec3 spacing) {
  Scene scene;
  scene.volume.file = file;
  scene.volume.dims = dims;
  scene.volume.type = type;
  scene.volume.range = range;
  scene.spacing = spacing;
  scene.spacing_from_scene = true;
  return make_volume(scene);
}

TEST(RawVolume, Uint8RoundTripByIndex) {
  TempDir dir;
  std::vector<std::uint8_t> values(3 * 2 * 2);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = std::uint8_t(i * 20);
  fs::path file = write_raw(dir.path() / "v.raw", values);
  Volume v = read_raw_volume(file, {3, 2, 2}, VoxelType::uint8, std::nullopt, {1.0, 2.0, 3.0});
  EXPECT_EQ(v.dims, glm::ivec3(3, 2, 2));
  EXPECT_EQ(v.spacing, glm::dvec3(1.0, 2.0, 3.0));
  EXPECT_EQ(v.type, VoxelType::uint8);
  // x fastest: voxel (x, y, z) is index x + 3 (y + 2 z).
  EXPECT_DOUBLE_EQ(v.normalized(2, 1, 1), values[2 + 3 * (1 + 2 * 1)] / 255.0);
  EXPECT_DOUBLE_EQ(v.normalized(1, 0, 1), values[1 + 3 * 2] / 255.0);
  EXPECT_DOUBLE_EQ(v.normalized(0, 0, 0), 0.0);
}

TEST(RawVolume, Uint16RoundTripByIndex) {
  TempDir dir;
  std::vector<std::uint16_t> values = {0, 1, 256, 65535, 1000, 40000, 7, 32768};
  fs::path file = write_raw(dir.path() / "v.raw", values);
  Volume v = read_raw_volume(file, {2, 2, 2}, VoxelType::uint16, std::nullopt, glm::dvec3(1.0));
  EXPECT_DOUBLE_EQ(v.normalized(0, 1, 0), 256.0 / 65535.0);  // distinguishes byte order
  EXPECT_DOUBLE_EQ(v.normalized(1, 1, 0), 1.0);
  EXPECT_DOUBLE_EQ(v.normalized(1, 0, 1), 40000.0 / 65535.0);
  EXPECT_DOUBLE_EQ(v.normalized(7), 32768.0 / 65535.0);
}

TEST(RawVolume, Int16RoundTripByIndex) {
  TempDir dir;
  std::vector<std::int16_t> values = {-32768, -1, 0, 32767, 256, -256};
  fs::path file = write_raw(dir.path() / "v.raw", values);
  Volume v = read_raw_volume(file, {3, 2, 1}, VoxelType::int16, std::nullopt, glm::dvec3(1.0));
  EXPECT_DOUBLE_EQ(v.normalized(0, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(v.normalized(1, 0, 0), 32767.0 / 65535.0);
  EXPECT_DOUBLE_EQ(v.normalized(2, 0, 0), 32768.0 / 65535.0);
  EXPECT_DOUBLE_EQ(v.normalized(0, 1, 0), 1.0);
  EXPECT_DOUBLE_EQ(v.normalized(1, 1, 0), (256.0 + 32768.0) / 65535.0);
  EXPECT_DOUBLE_EQ(v.normalized(2, 1, 0), (-256.0 + 32768.0) / 65535.0);
}

TEST(RawVolume, Float32RoundTripWithAndWithoutRange) {
  TempDir dir;
  std::vector<float> values = {-1.0f, 0.0f, 0.25f, 3.0f};
  fs::path file = write_raw(dir.path() / "v.raw", values);
  Volume raw = read_raw_volume(file, {4, 1, 1}, VoxelType::float32, std::nullopt, glm::dvec3(1.0));
  EXPECT_EQ(raw.value_range, glm::dvec2(0.0, 1.0));
  EXPECT_DOUBLE_EQ(raw.normalized(2, 0, 0), 0.25);
  EXPECT_DOUBLE_EQ(raw.normalized(3, 0, 0), 3.0);
  Volume ranged = read_raw_volume(file, {4, 1, 1}, VoxelType::float32, glm::dvec2(-1.0, 3.0), glm::dvec3(1.0));
  EXPECT_EQ(ranged.value_range, glm::dvec2(-1.0, 3.0));
  EXPECT_DOUBLE_EQ(ranged.normalized(0, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(ranged.normalized(1, 0, 0), 0.25);
  EXPECT_DOUBLE_EQ(ranged.normalized(3, 0, 0), 1.0);
}

TEST(RawVolume, WrongSizeNamesFileAndSizes) {
  TempDir dir;
  fs::path file = write_raw(dir.path() / "short.raw", std::vector<std::uint16_t>(7));
  std::string message = error_of([&] { read_raw_volume(file, {2, 2, 2}, VoxelType::uint16, std::nullopt, glm::dvec3(1.0)); });
  EXPECT_EQ(message, file.string() + ": size 14 bytes, but dims 2x2x2 of uint16 need 16 bytes");
  fs::path long_file = write_raw(dir.path() / "long.raw", std::vector<std::uint8_t>(9));
  message = error_of([&] { read_raw_volume(long_file, {2, 2, 2}, VoxelType::uint8, std::nullopt, glm::dvec3(1.0)); });
  EXPECT_NE(message.find("size 9 bytes"), std::string::npos) << message;
}

TEST(RawVolume, MissingFileNamesIt) {
  TempDir dir;
  fs::path file = dir.path() / "missing.raw";
  std::string message = error_of([&] { read_raw_volume(file, {1, 1, 1}, VoxelType::uint8, std::nullopt, glm::dvec3(1.0)); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  message = error_of([&] { read_raw_volume(dir.path(), {1, 1, 1}, VoxelType::uint8, std::nullopt, glm::dvec3(1.0)); });
  EXPECT_NE(message.find(dir.path().string()), std::string::npos) << message;
}

TEST(RawVolume, RejectsNanAndInfVoxels) {
  TempDir dir;
  std::vector<float> values(2 * 3 * 4, 0.5f);
  values[1 + 2 * (2 + 3 * 3)] = std::numeric_limits<float>::quiet_NaN();
  fs::path file = write_raw(dir.path() / "nan.raw", values);
  std::string message = error_of([&] { read_raw_volume(file, {2, 3, 4}, VoxelType::float32, std::nullopt, glm::dvec3(1.0)); });
  EXPECT_EQ(message, file.string() + ": voxel (1, 2, 3) is NaN; Strata rejects non-finite voxels");
  values[1 + 2 * (2 + 3 * 3)] = 0.5f;
  values[0] = -std::numeric_limits<float>::infinity();
  file = write_raw(dir.path() / "inf.raw", values);
  message = error_of([&] { read_raw_volume(file, {2, 3, 4}, VoxelType::float32, std::nullopt, glm::dvec3(1.0)); });
  EXPECT_NE(message.find("voxel (0, 0, 0) is -Inf"), std::string::npos) << message;
}

TEST(RawVolume, RejectsBadRangeAndDims) {
  TempDir dir;
  fs::path file = write_raw(dir.path() / "v.raw", std::vector<float>(1, 0.0f));
  auto read = [&](glm::ivec3 dims, VoxelType type, std::optional<glm::dvec2> range) {
    return error_of([&] { read_raw_volume(file, dims, type, range, glm::dvec3(1.0)); });
  };
  EXPECT_NE(read({4, 1, 2}, VoxelType::uint8, glm::dvec2(0.0, 1.0)).find("size 4 bytes"), std::string::npos);
  EXPECT_NE(read({65536, 65536, 65536}, VoxelType::uint8, std::nullopt).find("16 GiB"), std::string::npos);
}

VolumeSource generator_source(Generator generator, glm::ivec3 dims, VoxelType type) {
  VolumeSource source;
  source.generator = generator;
  source.dims = dims;
  source.type = type;
  return source;
}

double quantum(VoxelType type) {
  switch (type) {
    case VoxelType::uint8:
    case VoxelType::int8: return 1.0 / 255.0;
    case VoxelType::uint16:
    case VoxelType::int16: return 1.0 / 65535.0;
    case VoxelType::float32: return 1e-7;  // float rounding of a value in [0, 1]
  }
  return 0.0;
}

TEST(Generators, MarschnerLobbAnalyticValues) {
  // At the origin r = 0: rho = cos(2 pi 6) = 1, so f = (1 + 0.25 * 2) / 2.5 = 0.6.
  EXPECT_NEAR(marschner_lobb(0.0, 0.0, 0.0), 0.6, 1e-12);
  // z = 1, r = 1: sin = 1, rho = cos(2 pi 6 cos(pi / 2)) = cos(0) = 1, so f = 0.5 / 2.5.
  EXPECT_NEAR(marschner_lobb(1.0, 0.0, 1.0), 0.2, 1e-12);
  // z = -1: 1 - sin(-pi/2) = 2; r = 2/3 gives cos(pi/3) = 1/2, rho = cos(6 pi) = 1.
  EXPECT_NEAR(marschner_lobb(2.0 / 3.0, 0.0, -1.0), 1.0, 1e-12);
}

TEST(Generators, MarschnerLobbVoxelsMatchSignalForEachType) {
  const glm::ivec3 dims(20, 16, 12);
  for (VoxelType type : all_voxel_types) {
    Volume v = generate_volume(generator_source(Generator::marschner_lobb, dims, type), glm::dvec3(0.1, 0.2, 0.3));
    ASSERT_EQ(v.data.size(), v.voxel_count() * voxel_size(type));
    EXPECT_EQ(v.spacing, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_EQ(v.value_range, glm::dvec2(0.0, 1.0));
    double worst = 0.0;
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          double expected = marschner_lobb(-1.0 + 2.0 * (i + 0.5) / dims.x, -1.0 + 2.0 * (j + 0.5) / dims.y,
                                           -1.0 + 2.0 * (k + 0.5) / dims.z);
          worst = std::max(worst, std::abs(v.normalized(std::size_t(i), std::size_t(j), std::size_t(k)) - expected));
        }
    EXPECT_LE(worst, 0.5 * quantum(type) * (1 + 1e-9)) << to_string(type);
  }
}

TEST(Generators, MarschnerLobbSpecificVoxel) {
  Volume v = generate_volume(generator_source(Generator::marschner_lobb, {8, 8, 8}, VoxelType::float32), glm::dvec3(1.0));
  // Voxel (5, 2, 7) sits at x = -1 + 11/8, y = -1 + 5/8, z = -1 + 15/8.
  EXPECT_NEAR(v.normalized(5, 2, 7), marschner_lobb(0.375, -0.375, 0.875), 1e-7);
}

TEST(Generators, ConstantQuantizesWithinHalfQuantum) {
  for (VoxelType type : all_voxel_types) {
    for (double value : {0.0, 0.123456, 0.5, 0.7071, 1.0}) {
      VolumeSource source = generator_source(Generator::constant, {3, 4, 5}, type);
      source.value = value;
      Volume v = generate_volume(source, glm::dvec3(1.0));
      for (std::size_t i = 0; i < v.voxel_count(); i += 7)
        EXPECT_LE(std::abs(v.normalized(i) - value), 0.5 * quantum(type)) << to_string(type) << " " << value;
    }
  }
}

TEST(Generators, Int16StoresSignFlippedCodes) {
  VolumeSource source = generator_source(Generator::constant, {1, 1, 1}, VoxelType::int16);
  source.value = 0.0;
  std::int16_t stored;
  std::memcpy(&stored, generate_volume(source, glm::dvec3(1.0)).data.data(), 2);
  EXPECT_EQ(stored, -32768);
  source.value = 1.0;
  std::memcpy(&stored, generate_volume(source, glm::dvec3(1.0)).data.data(), 2);
  EXPECT_EQ(stored, 32767);
}

TEST(Generators, SphereInsideAndOutside) {
  VolumeSource source = generator_source(Generator::sphere, {10, 10, 10}, VoxelType::uint8);
  source.value_inside = 0.8;
  source.value_outside = 0.2;
  source.radius = 1.2;  // world units; the box is [-2.5, 2.5]^3 with spacing 0.5
  Volume v = generate_volume(source, glm::dvec3(0.5));
  // Voxel 4 and 5 have centres at -0.25 and +0.25; voxel 0 at -2.25.
  EXPECT_NEAR(v.normalized(4, 5, 4), 0.8, 0.5 / 255.0);
  EXPECT_NEAR(v.normalized(6, 5, 5), 0.8, 0.5 / 255.0);  // |p| = sqrt(0.75^2 + 2 * 0.25^2) = 0.83
  EXPECT_NEAR(v.normalized(7, 5, 5), 0.2, 0.5 / 255.0);  // |p| = sqrt(1.25^2 + 2 * 0.25^2) = 1.30
  EXPECT_NEAR(v.normalized(0, 0, 0), 0.2, 0.5 / 255.0);
}

TEST(Generators, SphereDefaultRadiusIsFractionOfSmallestExtent) {
  VolumeSource source = generator_source(Generator::sphere, {20, 20, 10}, VoxelType::uint8);
  Volume v = generate_volume(source, glm::dvec3(1.0));  // smallest extent 10, so radius 4
  EXPECT_EQ(v.normalized(10, 13, 5), 1.0);  // centre (0.5, 3.5, 0.5): |p| = 3.57
  EXPECT_EQ(v.normalized(10, 14, 5), 0.0);  // centre (0.5, 4.5, 0.5): |p| = 4.55
  EXPECT_EQ(v.normalized(13, 10, 5), 1.0);
  EXPECT_EQ(v.normalized(14, 10, 5), 0.0);
}

TEST(Generators, RejectsBadSources) {
  VolumeSource no_generator;
  no_generator.dims = {1, 1, 1};
  EXPECT_THROW(generate_volume(no_generator, glm::dvec3(1.0)), InputError);
  EXPECT_THROW(generate_volume(generator_source(Generator::constant, {0, 4, 4}, VoxelType::uint8), glm::dvec3(1.0)),
               InputError);
  EXPECT_THROW(generate_volume(generator_source(Generator::constant, {65536, 65536, 2}, VoxelType::float32),
                               glm::dvec3(1.0)),
               InputError);
}

TEST(Generators, SlicesSplitAcrossThreadsCoverEveryVoxel) {
  // Odd depths exercise the remainder of the per-thread split.
  for (int depth : {1, 3, 7, 17}) {
    VolumeSource source = generator_source(Generator::constant, {2, 3, depth}, VoxelType::uint8);
    source.value = 1.0;
    Volume v = generate_volume(source, glm::dvec3(1.0));
    for (std::size_t i = 0; i < v.voxel_count(); ++i) ASSERT_EQ(v.normalized(i), 1.0) << depth << " " << i;
  }
}

}  // namespace
}  // namespace strata
