// Voxel values as files state them: int8 and the 32-bit integers, a header's rescale (NIfTI's
// scl_slope and scl_inter) folded into the value map, and a scene's range on integer data (its
// window), given in the file's rescaled units (HU for CT).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nifti2_io.h>

#include "temp_dir.hpp"
#include "test_files.hpp"

#include <strata/core/volume.hpp>
#include <strata/io/volume_file.hpp>

namespace strata {
namespace {

namespace fs = std::filesystem;
using testing::error_of;
using testing::TempDir;

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

// A .nii of `values` (x fastest) written by niftilib, with the given rescale.
template <class T>
fs::path write_nifti(const fs::path& file, glm::ivec3 dims, int datatype, const std::vector<T>& values,
                     float slope = 0.0f, float intercept = 0.0f) {
  const int64_t shape[8] = {3, dims.x, dims.y, dims.z, 1, 1, 1, 1};
  nifti_image* image = nifti_make_new_nim(shape, datatype, 1);
  std::memcpy(image->data, values.data(), values.size() * sizeof(T));
  image->scl_slope = slope;
  image->scl_inter = intercept;
  if (nifti_set_filenames(image, file.c_str(), 0, 1) != 0) throw std::runtime_error("nifti_set_filenames");
  nifti_image_write(image);
  nifti_image_free(image);
  return file;
}

Volume load(const fs::path& file, std::optional<glm::dvec2> range = std::nullopt) {
  return read_volume_file(read_volume_file_info(file, {}), range);
}

TEST(Intensity, Int8MapsItsFullRangeLikeTheSignFlippedTexture) {
  TempDir dir;
  const fs::path file = write_nifti<std::int8_t>(dir / "i8.nii", {4, 1, 1}, DT_INT8, {-128, -1, 0, 127});
  const Volume v = load(file);
  ASSERT_EQ(v.type, VoxelType::int8);
  EXPECT_EQ(v.normalized(0, 0, 0), 0.0);
  EXPECT_DOUBLE_EQ(v.normalized(1, 0, 0), 127.0 / 255.0);
  EXPECT_DOUBLE_EQ(v.normalized(2, 0, 0), 128.0 / 255.0);
  EXPECT_EQ(v.normalized(3, 0, 0), 1.0);
}

// CT stored as unsigned values with scl_inter -1024 (as dcm2niix writes many scanners' series) and
// the same CT stored in HU: a scene's range in HU gives both the same normalized values.
TEST(Intensity, ARangeInRescaledUnitsMapsStoredAndRescaledFilesAlike) {
  TempDir dir;
  const std::vector<std::int16_t> hu = {-1024, -1000, 0, 40, 1000, 3071};
  std::vector<std::uint16_t> stored;
  for (std::int16_t x : hu) stored.push_back(std::uint16_t(x + 1024));
  const Volume direct = load(write_nifti(dir / "hu.nii", {6, 1, 1}, DT_INT16, hu), glm::dvec2(-1000, 1000));
  const Volume rescaled =
      load(write_nifti(dir / "ct.nii", {6, 1, 1}, DT_UINT16, stored, 1.0f, -1024.0f), glm::dvec2(-1000, 1000));
  ASSERT_EQ(rescaled.type, VoxelType::uint16);  // the stored type is kept: the rescale is in the map
  for (int x = 0; x < 6; ++x) {
    EXPECT_NEAR(rescaled.normalized(x, 0, 0), (hu[std::size_t(x)] + 1000.0) / 2000.0, 1e-15) << x;
    EXPECT_NEAR(rescaled.normalized(x, 0, 0), direct.normalized(x, 0, 0), 1e-15) << x;
  }
  // A slope too: stored 2 per HU.
  std::vector<std::int16_t> doubled;
  for (std::int16_t x : hu) doubled.push_back(std::int16_t(2 * x / 3));
  const Volume sloped =
      load(write_nifti(dir / "s.nii", {6, 1, 1}, DT_INT16, doubled, 1.5f, 0.0f), glm::dvec2(-1000, 1000));
  for (int x = 0; x < 6; ++x)
    EXPECT_NEAR(sloped.normalized(x, 0, 0), (1.5 * doubled[std::size_t(x)] + 1000.0) / 2000.0, 1e-15) << x;
}

// The window reaches the GPU as the texture's value map: u * scale + offset of the UNORM texel u
// that a stored value samples to is the value map of the stored value.
TEST(Intensity, TheTextureMapOfAWindowComposesTheUnormDecode) {
  for (VoxelType type : {VoxelType::uint8, VoxelType::int8, VoxelType::uint16, VoxelType::int16}) {
    Volume v;
    v.dims = {1, 1, 1};
    v.type = type;
    v.integer_range = glm::dvec2(-20.0, 100.0);
    const glm::dvec2 map = v.texture_value_scale_offset();
    const glm::dvec2 t = integer_type_range(type);
    for (double raw : {t.x, 0.0, 37.0, t.y}) {
      const double u = (raw - t.x) / (t.y - t.x);
      EXPECT_NEAR(u * map.x + map.y, v.value_map()(raw), 1e-12) << to_string(type) << " " << raw;
    }
    EXPECT_NEAR(v.value_map()(-20.0), 0.0, 1e-15);
    EXPECT_NEAR(v.value_map()(100.0), 1.0, 1e-15);
  }
}

TEST(Intensity, Int32AndUint32AreExactFloat32AndBeyond2To24IsRefused) {
  TempDir dir;
  const std::vector<std::int32_t> values = {-16777216, -5, 0, 16777216};
  const Volume v = load(write_nifti(dir / "i32.nii", {4, 1, 1}, DT_INT32, values));
  ASSERT_EQ(v.type, VoxelType::float32);
  for (int x = 0; x < 4; ++x) {
    float f;
    std::memcpy(&f, v.voxels().data() + 4 * x, 4);
    EXPECT_EQ(double(f), double(values[std::size_t(x)])) << x;
  }
  EXPECT_EQ(v.value_range, glm::dvec2(-16777216.0, 16777216.0));  // the data's own, as for float data
  const std::vector<std::uint32_t> big = {1, 16777217};
  const std::string message = error_of([&] { load(write_nifti(dir / "u32.nii", {2, 1, 1}, DT_UINT32, big)); });
  EXPECT_CONTAINS(message, "u32.nii: voxel (1, 0, 0) is 16777217, which float32");
}

TEST(Intensity, AFallingRescaleIsRefusedNamingTheFields) {
  TempDir dir;
  const fs::path file = write_nifti<std::int16_t>(dir / "neg.nii", {2, 1, 1}, DT_INT16, {1, 2}, -1.0f, 5.0f);
  EXPECT_CONTAINS(error_of([&] { load(file); }), "neg.nii: scl_slope -1 and scl_inter 5: Strata needs a finite slope > 0");
  // (niftilib itself turns a non-finite scl_slope or scl_inter into 0 when it reads the header.)
}

}  // namespace
}  // namespace strata
