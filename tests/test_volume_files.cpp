// The volume file readers (engine/volume_files/) against fixtures with known voxels, written here byte by
// byte or by the formats' own libraries (niftilib, the NetCDF library, zlib), in both byte orders and
// raw and compressed; what bad input gets; and the three real datasets of scripts/fetch-data, loaded
// and rendered are in test_real_datasets.cpp.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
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
#include <netcdf.h>
#include <nlohmann/json.hpp>
#include <nifti2_io.h>
#include <zlib.h>

#include <strata/core/camera.hpp>
#include <strata/core/image.hpp>
#include <strata/core/scene.hpp>
#include <strata/io/invesalius_reader.hpp>
#include <strata/io/volume_file.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::TempDir;
using testing::error_of;
using testing::gzip_bytes;
using testing::write_file;
using testing::zlib_bytes;

// Values in the given byte order, byte by byte, whatever the host's.
template <class T>
std::string encode(const std::vector<T>& values, ByteOrder order) {
  std::string out;
  for (T v : values) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &v, sizeof(T));
    bool native_big = std::endian::native == std::endian::big;
    if ((order == ByteOrder::big) != native_big) std::reverse(bytes, bytes + sizeof(T));
    out.append(bytes, sizeof(T));
  }
  return out;
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

Volume load(const fs::path& file, VolumeFileRequest request = {}, std::optional<glm::dvec2> range = std::nullopt) {
  return read_volume_file(read_volume_file_info(file, request), range);
}
std::string load_error(const fs::path& file, VolumeFileRequest request = {}) {
  return error_of([&] { load(file, request); });
}

template <class T>
T voxel(const Volume& v, int x, int y, int z) {
  T value;
  std::size_t index = std::size_t(x) + std::size_t(v.dims.x) * (std::size_t(y) + std::size_t(v.dims.y) * std::size_t(z));
  std::memcpy(&value, v.voxels().data() + index * sizeof(T), sizeof(T));
  return value;
}

// 0, 1, 2, ...: every voxel differs, so a wrong index or byte order shows.
template <class T>
std::vector<T> ramp(std::size_t n, T scale = T(1), T offset = T(0)) {
  std::vector<T> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = T(T(i) * scale + offset);
  return v;
}

// ---------------------------------------------------------------- NRRD

std::string nrrd_header(const std::string& fields) { return "NRRD0004\n# written by test_volume_files\n" + fields + "\n"; }

TEST(Nrrd, RawLittleEndianUint16ByIndexWithSpacings) {
  TempDir dir;
  std::vector<std::uint16_t> values = ramp<std::uint16_t>(4 * 3 * 2, 257);
  fs::path file = write_file(dir / "v.nrrd", nrrd_header("type: unsigned short\ndimension: 3\nsizes: 4 3 2\n"
                                                          "endian: little\nencoding: raw\nspacings: 0.5 0.25 2\n") +
                                                 encode(values, ByteOrder::little));
  Volume v = load(file);
  EXPECT_EQ(v.dims, glm::ivec3(4, 3, 2));
  EXPECT_EQ(v.type, VoxelType::uint16);
  EXPECT_EQ(v.spacing, glm::dvec3(0.5, 0.25, 2.0));
  EXPECT_EQ(voxel<std::uint16_t>(v, 0, 0, 0), 0);
  EXPECT_EQ(voxel<std::uint16_t>(v, 3, 0, 0), 3 * 257);
  EXPECT_EQ(voxel<std::uint16_t>(v, 1, 2, 1), (1 + 4 * (2 + 3 * 1)) * 257);
  ASSERT_TRUE(v.file_info);
  EXPECT_EQ(v.file_info->format, FileFormat::nrrd);
  EXPECT_EQ(v.file_info->data.encoding, Encoding::raw);
  EXPECT_EQ(v.file_info->data.file_offset(), fs::file_size(file) - values.size() * 2);
}

TEST(Nrrd, RawBigEndianInt16WithSpaceDirections) {
  TempDir dir;
  std::vector<std::int16_t> values = ramp<std::int16_t>(2 * 2 * 3, -300, 1000);
  fs::path file = write_file(dir / "v.nrrd", nrrd_header("type: short\ndimension: 3\nspace: right-anterior-superior\n"
                                                          "sizes: 2 2 3\nspace directions: (0,0.8,0) (0.6,0,0) (0,0,-1.5)\n"
                                                          "endian: big\nencoding: raw\nkinds: domain domain domain\n") +
                                                 encode(values, ByteOrder::big));
  Volume v = load(file);
  EXPECT_EQ(v.type, VoxelType::int16);
  EXPECT_DOUBLE_EQ(v.spacing.x, 0.8);
  EXPECT_DOUBLE_EQ(v.spacing.y, 0.6);
  EXPECT_DOUBLE_EQ(v.spacing.z, 1.5);
  EXPECT_EQ(voxel<std::int16_t>(v, 1, 0, 0), 700);
  EXPECT_EQ(voxel<std::int16_t>(v, 1, 1, 2), std::int16_t(1000 - 300 * (1 + 2 * (1 + 2 * 2))));
  EXPECT_EQ(v.file_info->data.byte_order, ByteOrder::big);
}

TEST(Nrrd, GzipFloat32AndFloat64AsFloat32) {
  TempDir dir;
  std::vector<float> f = ramp<float>(3 * 2 * 2, 0.5f, -1.0f);
  fs::path a = write_file(dir / "f.nrrd", nrrd_header("type: float\ndimension: 3\nsizes: 3 2 2\nendian: little\n"
                                                       "encoding: gzip\n") + gzip_bytes(encode(f, ByteOrder::little)));
  Volume va = load(a);
  EXPECT_EQ(va.type, VoxelType::float32);
  EXPECT_EQ(voxel<float>(va, 2, 1, 1), f[2 + 3 * (1 + 2 * 1)]);
  // Without a range anywhere, the data's own min and max map to [0, 1].
  EXPECT_EQ(va.value_range, glm::dvec2(-1.0, 4.5));
  EXPECT_EQ(va.file_info->data.encoding, Encoding::gzip);
  std::vector<double> d = ramp<double>(3 * 2 * 2, 0.25, 10.0);
  fs::path b = write_file(dir / "d.nrrd", nrrd_header("type: double\ndimension: 3\nsizes: 3 2 2\nendian: big\n"
                                                       "encoding: gz\n") + gzip_bytes(encode(d, ByteOrder::big)));
  Volume vb = load(b, {}, glm::dvec2(0.0, 20.0));
  EXPECT_EQ(vb.type, VoxelType::float32);
  EXPECT_EQ(vb.value_range, glm::dvec2(0.0, 20.0));
  EXPECT_FLOAT_EQ(voxel<float>(vb, 1, 1, 0), float(d[1 + 3]));
  EXPECT_EQ(vb.file_info->stored_type, StoredType::float64);
}

TEST(Nrrd, DetachedHeaderWithByteSkipAndLineSkip) {
  TempDir dir;
  std::vector<std::uint8_t> values = ramp<std::uint8_t>(2 * 2 * 2, 9);
  write_file(dir / "data.bin", "two lines\nof preamble\n" + std::string(3, 'x') + encode(values, ByteOrder::little));
  fs::path header = write_file(dir / "v.nhdr", nrrd_header("type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                                                            "data file: data.bin\nline skip: 2\nbyte skip: 3\n"));
  Volume v = load(header);
  EXPECT_EQ(voxel<std::uint8_t>(v, 1, 1, 1), 63);
  EXPECT_EQ(v.file_info->data.file, dir / "data.bin");
  EXPECT_EQ(v.file_info->data.file_offset(), 22u + 3u);
  EXPECT_FALSE(v.file_info->has_spacing);
  write_file(dir / "tail.bin", std::string(100, '?') + encode(values, ByteOrder::little));
  fs::path tail = write_file(dir / "t.nhdr", nrrd_header("type: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                                                          "datafile: tail.bin\nbyte skip: -1\n"));
  EXPECT_EQ(voxel<std::uint8_t>(load(tail), 0, 1, 0), 18);
}

TEST(Nrrd, FourthAxisIsTimeSteps) {
  TempDir dir;
  std::vector<std::int16_t> values = ramp<std::int16_t>(2 * 2 * 1 * 3);
  fs::path file = write_file(dir / "t.nrrd", nrrd_header("type: int16\ndimension: 4\nsizes: 2 2 1 3\nendian: little\n"
                                                          "encoding: raw\n") + encode(values, ByteOrder::little));
  VolumeFileInfo info = read_volume_file_info(file, {"", 2});
  EXPECT_EQ(info.time_steps, 3);
  EXPECT_EQ(info.time_step, 2);
  EXPECT_EQ(voxel<std::int16_t>(read_volume_file(info, std::nullopt), 1, 1, 0), 4 * 2 + 3);
  EXPECT_CONTAINS(load_error(file, {"", 3}), "time_step 3 is out of range: it has 3 time step(s), 0 to 2");
}

// ---------------------------------------------------------------- MetaImage

TEST(MetaImage, LocalUncompressedLittleEndian) {
  TempDir dir;
  std::vector<std::uint16_t> values = ramp<std::uint16_t>(3 * 2 * 2, 1000);
  fs::path file = write_file(dir / "v.mha", "ObjectType = Image\nNDims = 3\nDimSize = 3 2 2\nElementType = MET_USHORT\n"
                                            "ElementSpacing = 1.5 1 0.5\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
                                            "CompressedData = False\nElementDataFile = LOCAL\n" +
                                                encode(values, ByteOrder::little));
  Volume v = load(file);
  EXPECT_EQ(v.dims, glm::ivec3(3, 2, 2));
  EXPECT_EQ(v.spacing, glm::dvec3(1.5, 1.0, 0.5));
  EXPECT_EQ(voxel<std::uint16_t>(v, 2, 1, 1), 11000);
  EXPECT_EQ(v.file_info->format, FileFormat::metaimage);
}

TEST(MetaImage, DetachedBigEndianWithHeaderSize) {
  TempDir dir;
  std::vector<std::int16_t> values = ramp<std::int16_t>(2 * 3 * 2, -7, 5);
  write_file(dir / "v.raw", std::string(16, '\0') + encode(values, ByteOrder::big));
  fs::path file = write_file(dir / "v.mhd", "NDims = 3\nDimSize = 2 3 2\nElementType = MET_SHORT\nElementSize = 2 2 2\n"
                                            "HeaderSize = 16\nElementByteOrderMSB = True\nElementDataFile = v.raw\n");
  Volume v = load(file);
  EXPECT_EQ(voxel<std::int16_t>(v, 1, 2, 1), std::int16_t(5 - 7 * (1 + 2 * (2 + 3))));
  EXPECT_EQ(v.spacing, glm::dvec3(2.0));
  EXPECT_EQ(v.file_info->data.file_offset(), 16u);
  EXPECT_EQ(v.file_info->data.byte_order, ByteOrder::big);
}

TEST(MetaImage, ZlibCompressedFloatWithElementRange) {
  TempDir dir;
  std::vector<float> values = ramp<float>(2 * 2 * 2, 1.5f);
  fs::path file = write_file(dir / "c.mha", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FLOAT\nCompressedData = True\n"
                                            "ElementMin = 0\nElementMax = 12\nElementDataFile = LOCAL\n" +
                                                zlib_bytes(encode(values, ByteOrder::little)));
  Volume v = load(file);
  EXPECT_EQ(v.file_info->data.encoding, Encoding::zlib);
  EXPECT_EQ(v.value_range, glm::dvec2(0.0, 12.0));
  EXPECT_EQ(voxel<float>(v, 1, 1, 1), 10.5f);
}

// ---------------------------------------------------------------- NIfTI

// A NIfTI-1 header of 348 bytes, the 4-byte extension flag, then the data at vox_offset 352.
template <class T>
void put(std::string& h, std::size_t at, T value, ByteOrder order) {
  std::string bytes = encode(std::vector<T>{value}, order);
  h.replace(at, sizeof(T), bytes);
}

std::string nifti1_header(const std::vector<std::int16_t>& dims, std::int16_t datatype, std::int16_t bitpix,
                          glm::vec3 pixdim, ByteOrder order) {
  std::string h(352, '\0');
  put<std::int32_t>(h, 0, 348, order);
  put<std::int16_t>(h, 40, std::int16_t(dims.size()), order);
  for (std::size_t i = 0; i < 7; ++i) put<std::int16_t>(h, 42 + 2 * i, i < dims.size() ? dims[i] : 1, order);
  put<std::int16_t>(h, 70, datatype, order);
  put<std::int16_t>(h, 72, bitpix, order);
  put<float>(h, 76, 1.0f, order);
  for (int i = 0; i < 3; ++i) put<float>(h, 80 + 4 * std::size_t(i), pixdim[i], order);
  put<float>(h, 92, 1.0f, order);
  put<float>(h, 108, 352.0f, order);
  h.replace(344, 4, std::string("n+1\0", 4));
  return h;
}

TEST(Nifti, HandMadeLittleEndianUint8) {
  TempDir dir;
  std::vector<std::uint8_t> values = ramp<std::uint8_t>(4 * 3 * 2, 10);
  fs::path file = write_file(dir / "v.nii", nifti1_header({4, 3, 2}, DT_UINT8, 8, {0.5f, 0.75f, 3.0f}, ByteOrder::little) +
                                                encode(values, ByteOrder::little));
  Volume v = load(file);
  EXPECT_EQ(v.dims, glm::ivec3(4, 3, 2));
  EXPECT_EQ(v.type, VoxelType::uint8);
  EXPECT_EQ(v.spacing, glm::dvec3(0.5, 0.75, 3.0));
  EXPECT_EQ(voxel<std::uint8_t>(v, 3, 2, 1), 230);
  EXPECT_EQ(v.file_info->data.file_offset(), 352u);
  EXPECT_EQ(v.file_info->data.encoding, Encoding::raw);
}

TEST(Nifti, HandMadeBigEndianInt16AndGzipFloat) {
  TempDir dir;
  std::vector<std::int16_t> values = ramp<std::int16_t>(2 * 2 * 2, -1000, 3000);
  fs::path file = write_file(dir / "b.nii", nifti1_header({2, 2, 2}, DT_INT16, 16, {1, 1, 1}, ByteOrder::big) +
                                                encode(values, ByteOrder::big));
  Volume v = load(file);
  EXPECT_EQ(v.file_info->data.byte_order, ByteOrder::big);
  EXPECT_EQ(voxel<std::int16_t>(v, 1, 1, 1), -4000);
  std::vector<float> f = ramp<float>(3 * 1 * 2, 0.5f);
  fs::path gz = write_file(dir / "f.nii.gz", gzip_bytes(nifti1_header({3, 1, 2}, DT_FLOAT32, 32, {2, 2, 2}, ByteOrder::little) +
                                                        encode(f, ByteOrder::little)));
  Volume vf = load(gz);
  EXPECT_EQ(vf.file_info->data.encoding, Encoding::gzip);
  EXPECT_EQ(vf.file_info->data.offset, 352u);
  EXPECT_EQ(voxel<float>(vf, 2, 0, 1), 2.5f);
}

// Written by niftilib itself, the library other tools use: a 4D uint16 .nii.gz.
TEST(Nifti, WrittenByNiftilibWithTimeSteps) {
  TempDir dir;
  std::int64_t dims[8] = {4, 3, 2, 2, 3, 1, 1, 1};
  nifti_image* image = nifti_make_new_nim(dims, DT_UINT16, 1);
  ASSERT_NE(image, nullptr);
  image->dx = image->pixdim[1] = 0.9;
  image->dy = image->pixdim[2] = 1.1;
  image->dz = image->pixdim[3] = 2.5;
  auto* data = static_cast<std::uint16_t*>(image->data);
  for (int i = 0; i < 3 * 2 * 2 * 3; ++i) data[i] = std::uint16_t(i * 100);
  fs::path file = dir / "lib.nii.gz";
  ASSERT_EQ(nifti_set_filenames(image, file.c_str(), 0, 1), 0);
  nifti_image_write(image);
  nifti_image_free(image);
  Volume v = load(file, {"", 1});
  EXPECT_EQ(v.dims, glm::ivec3(3, 2, 2));
  EXPECT_EQ(v.file_info->time_steps, 3);
  EXPECT_NEAR(v.spacing.z, 2.5, 1e-6);
  EXPECT_EQ(voxel<std::uint16_t>(v, 2, 1, 0), (12 + 2 + 3 * 1) * 100);
}

// ---------------------------------------------------------------- NetCDF

void nc_ok(int status) { ASSERT_EQ(status, NC_NOERR) << nc_strerror(status); }

// TEMP(time, depth, lat, lon): depth is positive down and uneven, lat decreases, so z and y are
// flipped; file voxel (t, k, j, i) holds 100 t + 10 k + j + 0.1 i, and (0, 0, 0, 0) is the fill value.
fs::path write_netcdf(const fs::path& file, bool salt_nan) {
  int nc, t, z, y, x, vt, vz, vy, vx, vs;
  nc_ok(nc_create(file.c_str(), NC_CLOBBER, &nc));
  nc_ok(nc_def_dim(nc, "time", NC_UNLIMITED, &t));
  nc_ok(nc_def_dim(nc, "depth", 3, &z));
  nc_ok(nc_def_dim(nc, "lat", 2, &y));
  nc_ok(nc_def_dim(nc, "lon", 4, &x));
  nc_ok(nc_def_var(nc, "depth", NC_DOUBLE, 1, &z, &vz));
  nc_ok(nc_put_att_text(nc, vz, "positive", 4, "down"));
  nc_ok(nc_def_var(nc, "lat", NC_DOUBLE, 1, &y, &vy));
  nc_ok(nc_def_var(nc, "lon", NC_DOUBLE, 1, &x, &vx));
  int dims4[4] = {t, z, y, x}, dims3[3] = {z, y, x};
  nc_ok(nc_def_var(nc, "TEMP", NC_FLOAT, 4, dims4, &vt));
  float fill = -1e34f;
  nc_ok(nc_put_att_float(nc, vt, "_FillValue", NC_FLOAT, 1, &fill));
  nc_ok(nc_def_var(nc, "SALT", NC_FLOAT, 3, dims3, &vs));
  nc_ok(nc_enddef(nc));
  double depth[3] = {0, 10, 30}, lat[2] = {10, 5}, lon[4] = {0, 2, 4, 6};
  nc_ok(nc_put_var_double(nc, vz, depth));
  nc_ok(nc_put_var_double(nc, vy, lat));
  nc_ok(nc_put_var_double(nc, vx, lon));
  std::vector<float> temp;
  for (int ti = 0; ti < 2; ++ti)
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) temp.push_back(float(100 * ti + 10 * k + j) + 0.1f * float(i));
  temp[0] = fill;
  std::size_t start[4] = {0, 0, 0, 0}, count[4] = {2, 3, 2, 4};
  nc_ok(nc_put_vara_float(nc, vt, start, count, temp.data()));
  std::vector<float> salt(24, 35.0f);
  if (salt_nan) salt[5] = std::numeric_limits<float>::quiet_NaN();
  nc_ok(nc_put_var_float(nc, vs, salt.data()));
  nc_ok(nc_close(nc));
  return file;
}

TEST(NetCdf, VariableTimeStepFlipsAndFill) {
  TempDir dir;
  fs::path file = write_netcdf(dir / "ocean.nc", false);
  EXPECT_CONTAINS(load_error(file), "several variables (TEMP, SALT); choose one with \"variable\"");
  VolumeFileInfo info = read_volume_file_info(file, {"TEMP", 1});
  EXPECT_EQ(info.dims, glm::ivec3(4, 2, 3));
  EXPECT_EQ(info.time_steps, 2);
  EXPECT_EQ(info.flipped, glm::bvec3(false, true, true));
  EXPECT_EQ(info.spacing, glm::dvec3(2.0, 5.0, 15.0));  // z: the mean step of 0, 10, 30
  ASSERT_EQ(info.warnings.size(), 1u);
  EXPECT_CONTAINS(info.warnings[0], "depth coordinates are unevenly spaced");
  ASSERT_TRUE(info.fill_value);
  Volume step1 = read_volume_file(info, std::nullopt);
  // Voxel (x, y, z) is file (i = x, j = 1 - y, k = 2 - z): north and up are +y and +z.
  EXPECT_FLOAT_EQ(voxel<float>(step1, 3, 0, 0), 100 + 20 + 1 + 0.3f);
  EXPECT_FLOAT_EQ(voxel<float>(step1, 0, 1, 2), 100.0f);
  Volume step0 = load(file, {"TEMP", 0});
  EXPECT_EQ(step0.value_range, glm::dvec2(0.1f, 21.3f));  // the data's min and max, without the fill
  // The fill voxel, file (0, 0, 0, 0), is voxel (0, 1, 2): one range width below lo, v = -1.
  EXPECT_NEAR(step0.normalized(0, 1, 2), -1.0, 1e-5);
  EXPECT_EQ(load(file, {"SALT", 0}).dims, glm::ivec3(4, 2, 3));
  // A classic file's description says where the raw (big-endian) data is: step 1's first value, file
  // voxel (1, 0, 0, 0), is 100 at data.offset.
  EXPECT_EQ(info.data.byte_order, ByteOrder::big);
  std::ifstream in(file, std::ios::binary);
  in.seekg(std::streamoff(info.data.file_offset()));
  std::string raw(4, '\0');
  in.read(raw.data(), 4);
  std::reverse(raw.begin(), raw.end());
  float first;
  std::memcpy(&first, raw.data(), 4);
  if constexpr (std::endian::native == std::endian::little) {
    EXPECT_EQ(first, 100.0f);
  }
  EXPECT_CONTAINS(load_error(file, {"PRES", 0}), "no variable \"PRES\" with 2 to 4 dimensions; it has TEMP, SALT");
}

TEST(NetCdf, NanThatIsNotTheFillValueIsRejected) {
  TempDir dir;
  fs::path file = write_netcdf(dir / "nan.nc", true);
  EXPECT_CONTAINS(load_error(file, {"SALT", 0}), "is NaN; Strata rejects non-finite voxels");
}

// ---------------------------------------------------------------- InVesalius (.inv3)

std::string tar_member(const std::string& name, const std::string& content) {
  std::string h(512, '\0');
  h.replace(0, name.size(), name);
  h.replace(100, 8, "0000644", 8);
  h.replace(108, 8, "0000000", 8);
  h.replace(116, 8, "0000000", 8);
  char size[12];
  std::snprintf(size, sizeof size, "%011o", unsigned(content.size()));
  h.replace(124, 12, size, 12);
  h.replace(136, 12, "00000000000", 12);
  h.replace(148, 8, "        ");
  h[156] = '0';
  h.replace(257, 6, "ustar", 6);
  h.replace(263, 2, "00");
  unsigned sum = 0;
  for (unsigned char c : h) sum += c;
  char check[8];
  std::snprintf(check, sizeof check, "%06o", sum);
  h.replace(148, 7, check, 7);
  return h + content + std::string((512 - content.size() % 512) % 512, '\0');
}

std::string inv3_plist(const std::string& dtype, const std::string& shape) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<!DOCTYPE plist PUBLIC \"-//Apple Computer//DTD PLIST 1.0//EN\" \"http://www.apple.com/DTDs/PropertyList-1.0.dtd\">\n"
         "<plist version=\"1.0\">\n<dict>\n  <key>matrix</key>\n  <dict>\n    <key>dtype</key><string>" + dtype +
         "</string>\n    <key>filename</key><string>matrix.dat</string>\n    <key>shape</key><array>" + shape +
         "</array>\n  </dict>\n  <key>modality</key><string>CT &amp; test</string>\n"
         "  <key>scalar_range</key><array><integer>-1024</integer><integer>3000</integer></array>\n"
         "  <key>spacing</key><array><real>0.5</real><real>0.75</real><real>2.0</real></array>\n"
         "  <key>flag</key><true/>\n</dict>\n</plist>\n";
}

const char* const shape_2_3_4 = "<integer>2</integer><integer>3</integer><integer>4</integer>";

TEST(InVesalius, TarGzWithPlistAndMatrix) {
  TempDir dir;
  std::vector<std::int16_t> values = ramp<std::int16_t>(4 * 3 * 2, 100, -1024);
  std::string plist = inv3_plist("int16", shape_2_3_4);
  std::string tar = tar_member("tmpabc/main.plist", plist) +
                    tar_member("tmpabc/mask_0.dat", std::string(700, 'm')) +
                    tar_member("tmpabc/matrix.dat", encode(values, ByteOrder::little)) + std::string(1024, '\0');
  fs::path file = write_file(dir / "p.inv3", gzip_bytes(tar));
  Volume v = load(file);
  EXPECT_EQ(v.dims, glm::ivec3(4, 3, 2));  // shape is (z, y, x)
  EXPECT_EQ(v.spacing, glm::dvec3(0.5, 0.75, 2.0));
  EXPECT_EQ(voxel<std::int16_t>(v, 3, 2, 1), -1024 + 100 * 23);
  EXPECT_EQ(v.file_info->value_range, glm::dvec2(-1024, 3000));
  // After the plist and the mask, each a 512-byte header and data padded to 512 bytes, and its own header.
  std::size_t padded_plist = (plist.size() + 511) / 512 * 512;
  EXPECT_EQ(v.file_info->data.offset, 512u + padded_plist + 512u + 1024u + 512u);
}

TEST(InVesalius, BigEndianDtypeAndShapeMismatch) {
  TempDir dir;
  std::vector<std::uint16_t> values = ramp<std::uint16_t>(24, 3);
  std::string tar = tar_member("matrix.dat", encode(values, ByteOrder::big)) +
                    tar_member("main.plist", inv3_plist(">u2", shape_2_3_4));
  EXPECT_EQ(voxel<std::uint16_t>(load(write_file(dir / "b.inv3", gzip_bytes(tar))), 1, 0, 0), 3);
  std::string wrong = tar_member("main.plist", inv3_plist("int16", "<integer>2</integer><integer>3</integer><integer>5</integer>")) +
                      tar_member("matrix.dat", encode(values, ByteOrder::little));
  EXPECT_CONTAINS(load_error(write_file(dir / "w.inv3", gzip_bytes(wrong))),
                  "the tar's matrix data has 48 bytes, but main.plist's dims 5x3x2 of int16 need 60");
}

TEST(InVesalius, PlistParsesToJson) {
  json p = parse_plist(inv3_plist("int16", shape_2_3_4), "x");
  EXPECT_EQ(p["matrix"]["shape"], json({2, 3, 4}));
  EXPECT_EQ(p["modality"], "CT & test");
  EXPECT_EQ(p["flag"], true);
  EXPECT_DOUBLE_EQ(p["spacing"][1].get<double>(), 0.75);
  EXPECT_CONTAINS(error_of([] { parse_plist("<plist><dict><key>a</key><foo/></dict></plist>", "x"); }),
                  "x: main.plist: unsupported element <foo/>");
  std::string nested = "<plist>";
  for (int i = 0; i < 100; ++i) nested += "<array>";
  EXPECT_CONTAINS(error_of([&] { parse_plist(nested, "x"); }), "nested too deeply");
}

// ---------------------------------------------------------------- raw with a sidecar, series, dispatch

TEST(Sidecar, BigEndianWithOffsetAndGzip) {
  TempDir dir;
  std::vector<std::uint16_t> values = ramp<std::uint16_t>(3 * 2 * 2, 1000);
  fs::path file = write_file(dir / "ct.raw", std::string(8, 'h') + encode(values, ByteOrder::big));
  write_file(dir / "ct.raw.json", R"({"dims": [3, 2, 2], "type": "uint16", "spacing": [1, 2, 3], "byte_order": "big", "offset": 8})");
  Volume v = load(file);
  EXPECT_EQ(v.spacing, glm::dvec3(1, 2, 3));
  EXPECT_EQ(voxel<std::uint16_t>(v, 2, 1, 1), 11000);
  EXPECT_EQ(v.file_info->format, FileFormat::raw_sidecar);
  fs::path gz = write_file(dir / "f.bin", gzip_bytes(encode(ramp<float>(8, 2.0f), ByteOrder::little)));
  write_file(dir / "f.bin.json", R"({"dims": [2, 2, 2], "type": "float32", "encoding": "gzip", "range": [0, 100], "fill_value": 6})");
  Volume f = load(gz);
  EXPECT_EQ(f.value_range, glm::dvec2(0, 100));
  EXPECT_FLOAT_EQ(voxel<float>(f, 1, 1, 1), 14.0f);
  EXPECT_FLOAT_EQ(voxel<float>(f, 1, 1, 0), -100.0f);  // the fill value 6: one range width below 0
  write_file(dir / "ct.raw.json", R"({"dims": [3, 2, 2], "type": "uint16", "endianness": "big"})");
  EXPECT_CONTAINS(load_error(file), "ct.raw.json: endianness: unknown key");
}

fs::path write_nrrd_step(const fs::path& file, std::uint8_t value, int sx = 2) {
  return write_file(file, nrrd_header("type: uint8\ndimension: 3\nsizes: " + std::to_string(sx) +
                                      " 1 1\nencoding: raw\nspacings: 1 1 1\n") + std::string(std::size_t(sx), char(value)));
}

TEST(Series, FolderInNaturalOrderAndPattern) {
  TempDir dir;
  fs::create_directories(dir / "frames");
  write_nrrd_step(dir / "frames/t2.nrrd", 2);
  write_nrrd_step(dir / "frames/t10.nrrd", 10);
  write_nrrd_step(dir / "frames/t1.nrrd", 1);
  write_file(dir / "frames/notes.txt", "not a volume");
  VolumeFileInfo info = read_volume_file_info(dir / "frames", {"", 2});
  EXPECT_EQ(info.time_steps, 3);
  EXPECT_EQ(info.file, dir / "frames/t10.nrrd");
  EXPECT_EQ(voxel<std::uint8_t>(read_volume_file(info, std::nullopt), 1, 0, 0), 10);
  EXPECT_EQ(voxel<std::uint8_t>(load(dir / "frames/t*.nrrd", {"", 1}), 0, 0, 0), 2);
  EXPECT_CONTAINS(load_error(dir / "frames/t?.nrrd", {"", 2}), "time_step 2 is out of range: it has 2 time step(s)");
  write_nrrd_step(dir / "frames/t3.nrrd", 3, 5);
  EXPECT_CONTAINS(load_error(dir / "frames", {"", 0}), "t3.nrrd: dims 5x1x1 of uint8, unlike the series' first file");
  EXPECT_CONTAINS(load_error(dir / "nothing/*.nrrd"), "cannot open folder");
}

TEST(Dispatch, MagicBytesDecideAnUnknownExtensionAndCheckAKnownOne) {
  TempDir dir;
  fs::path dat = write_file(dir / "v.dat", nrrd_header("type: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n") + "A");
  EXPECT_EQ(read_volume_file_info(dat, {}).format, FileFormat::nrrd);
  EXPECT_CONTAINS(load_error(write_file(dir / "x.nrrd", "P6 not a nrrd\n\n")), "not a NRRD file");
  EXPECT_CONTAINS(load_error(write_file(dir / "x.nii", std::string(400, 'z'))), "not a NIfTI file");
  EXPECT_CONTAINS(load_error(write_file(dir / "x.nc", "HDF4 or so")), "not a NetCDF file");
  EXPECT_CONTAINS(load_error(write_file(dir / "x.inv3", "plain text")), "not gzip data");
  EXPECT_CONTAINS(load_error(write_file(dir / "x.mha", "just some words\n")), "not a MetaImage header");
  EXPECT_CONTAINS(load_error(write_file(dir / "v.vol", "????")), "unknown format, and no \"dims\" and \"type\"");
  EXPECT_EQ(format_from_name("a/B.NII.GZ"), FileFormat::nifti);
  EXPECT_EQ(format_from_name("a/b.gz"), std::nullopt);
}

// ---------------------------------------------------------------- scenes

Scene scene_for(const fs::path& dir, const std::string& volume, const std::string& extra = "") {
  fs::path path = write_file(dir / "scene.json", "{\"volume\": " + volume + (extra.empty() ? "" : ", " + extra) + "}");
  return load_scene_file(path);
}

TEST(SceneFile, HeaderGivesDimsAndSpacingAndSceneSpacingWarns) {
  TempDir dir;
  write_file(dir / "v.nrrd", nrrd_header("type: int16\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n"
                                          "spacings: 0.5 0.5 1\n") + encode(ramp<std::int16_t>(8), ByteOrder::little));
  Volume plain = make_volume(scene_for(dir.path(), R"({"file": "v.nrrd"})"));
  EXPECT_EQ(plain.spacing, glm::dvec3(0.5, 0.5, 1.0));
  EXPECT_TRUE(plain.warnings.empty());
  Volume same = make_volume(scene_for(dir.path(), R"({"file": "v.nrrd"})", R"("spacing": [0.5, 0.5, 1])"));
  EXPECT_TRUE(same.warnings.empty());
  Volume over = make_volume(scene_for(dir.path(), R"({"file": "v.nrrd"})", R"("spacing": [1, 1, 2])"));
  EXPECT_EQ(over.spacing, glm::dvec3(1, 1, 2));
  ASSERT_EQ(over.warnings.size(), 1u);
  EXPECT_CONTAINS(over.warnings[0], "v.nrrd: the scene's spacing [1, 1, 2] overrides the file's [0.5, 0.5, 1]");
}

TEST(SceneFile, KeysThatHeadersOwnAreErrors) {
  TempDir dir;
  auto parse_error = [&](const std::string& volume) { return error_of([&] { scene_for(dir.path(), volume); }); };
  EXPECT_CONTAINS(parse_error(R"({"file": "v.nii", "dims": [1, 1, 1]})"), "volume.dims: not a key of a NIfTI file");
  EXPECT_CONTAINS(parse_error(R"({"file": "v.nrrd", "type": "uint8"})"), "volume.type: not a key of a NRRD file");
  EXPECT_CONTAINS(parse_error(R"({"file": "v.nrrd", "variable": "T"})"), "volume.variable: only NetCDF files");
  EXPECT_CONTAINS(parse_error(R"({"file": "v.raw", "type": "uint8"})"), "volume.dims: missing");
  EXPECT_CONTAINS(parse_error(R"({"file": "v.nc", "time_step": -1})"), "volume.time_step: must be an integer");
  EXPECT_CONTAINS(parse_error(R"({"generator": "sphere", "dims": [2, 2, 2], "time_step": 1})"),
                  "volume.time_step: not a key of the sphere generator");
  write_file(dir / "i.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n") + "A");
  // A range on integer data is its window: stored 65 ('A') of [0, 130] maps to 0.5.
  EXPECT_EQ(make_volume(scene_for(dir.path(), R"({"file": "i.nrrd", "range": [0, 130]})")).normalized(0, 0, 0), 0.5);
  write_file(dir / "r.raw", "AB");
  write_file(dir / "r.raw.json", R"({"dims": [2, 1, 1], "type": "uint8"})");
  EXPECT_CONTAINS(error_of([&] { make_volume(scene_for(dir.path(), R"({"file": "r.raw", "dims": [2, 1, 1]})")); }),
                  "both the scene (\"dims\") and the sidecar");
}

// ---------------------------------------------------------------- bad input

std::string nrrd_u16(const std::string& extra, std::size_t data_bytes) {
  return nrrd_header("type: uint16\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n" + extra) +
         std::string(data_bytes, '\1');
}

TEST(BadInput, TruncatedAndOverlongData) {
  TempDir dir;
  fs::path short_nrrd = write_file(dir / "s.nrrd", nrrd_u16("", 15));
  EXPECT_CONTAINS(load_error(short_nrrd), "s.nrrd: size");
  EXPECT_CONTAINS(load_error(short_nrrd), "-byte header and dims 2x2x2 of uint16 need");
  EXPECT_CONTAINS(load_error(write_file(dir / "l.nrrd", nrrd_u16("", 17))), "l.nrrd: size");
  std::string gz = gzip_bytes(std::string(16, '\2'));
  fs::path cut = write_file(dir / "c.nrrd", nrrd_header("type: uint16\ndimension: 3\nsizes: 2 2 2\nendian: little\n"
                                                         "encoding: gzip\n") + gz.substr(0, gz.size() - 12));
  EXPECT_CONTAINS(load_error(cut), "gzip data is truncated");
  fs::path nii = write_file(dir / "t.nii", nifti1_header({4, 4, 4}, DT_UINT8, 8, {1, 1, 1}, ByteOrder::little) + "abc");
  EXPECT_CONTAINS(load_error(nii), "t.nii: size 355 bytes, but a 352-byte header and dims 4x4x4 of uint8 need 416 bytes");
  EXPECT_CONTAINS(load_error(write_file(dir / "h.nii", std::string(100, '\0'))), "not a NIfTI file");
  std::vector<std::uint8_t> noise(4096);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = std::uint8_t((i * 2654435761u) >> 13);
  std::string whole = gzip_bytes(nifti1_header({16, 16, 16}, DT_UINT8, 8, {1, 1, 1}, ByteOrder::little) +
                                 encode(noise, ByteOrder::little));
  fs::path half = write_file(dir / "half.nii.gz", whole.substr(0, whole.size() / 2));
  EXPECT_CONTAINS(load_error(half), "half.nii.gz: gzip data is truncated: it ends after");
  fs::path stub = write_file(dir / "stub.nii.gz", gzip_bytes(std::string(200, '\0')));
  EXPECT_CONTAINS(load_error(stub), "stub.nii.gz: not a NIfTI file");
  fs::path cut_nii = write_file(dir / "cut.nii", nifti1_header({1, 1, 1}, DT_UINT8, 8, {1, 1, 1}, ByteOrder::little).substr(0, 300));
  EXPECT_CONTAINS(load_error(cut_nii), "cut.nii: truncated: 300 bytes, but the NIfTI header needs 348");
  fs::path nc = write_netcdf(dir / "t.nc", false);
  fs::resize_file(nc, fs::file_size(nc) - 20);
  EXPECT_CONTAINS(load_error(nc, {"TEMP", 0}), "t.nc: truncated: the data of TEMP ends at byte");
  std::string tar = tar_member("main.plist", inv3_plist("int16", shape_2_3_4)) + tar_member("matrix.dat", std::string(48, '\0'));
  std::string inv3 = gzip_bytes(tar);
  EXPECT_CONTAINS(load_error(write_file(dir / "t.inv3", inv3.substr(0, inv3.size() / 2))), "t.inv3: ");
}

TEST(BadInput, DimsThatOverflowOrAreZeroOrNegative) {
  TempDir dir;
  auto nrrd = [&](const std::string& sizes) {
    return load_error(write_file(dir / "d.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: " + sizes + "\nencoding: raw\n")));
  };
  EXPECT_CONTAINS(nrrd("65536 65536 65536"), "dims 65536x65536x65536 of uint8 need 281474976710656 bytes, more than the 16 GiB limit");
  EXPECT_CONTAINS(nrrd("99999999999999999999 1 1"), "sizes: \"99999999999999999999\" is not an integer");
  EXPECT_CONTAINS(nrrd("0 1 1"), "sizes 0 1 1 must each be in [1, 65536]");
  EXPECT_CONTAINS(nrrd("4 -2 1"), "sizes 4 -2 1 must each be in [1, 65536]");
  EXPECT_CONTAINS(nrrd("4 4"), "sizes has 2 values for dimension 3");
  fs::path mha = write_file(dir / "d.mha", "NDims = 3\nDimSize = 2 0 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n");
  EXPECT_CONTAINS(load_error(mha), "sizes 2 0 2 must each be in [1, 65536]");
  fs::path nii = write_file(dir / "d.nii", nifti1_header({2, 0, 2}, DT_UINT8, 8, {1, 1, 1}, ByteOrder::little));
  EXPECT_CONTAINS(load_error(nii), "d.nii: sizes 2 0 2 must each be in [1, 65536]");
  fs::path big = write_file(dir / "big.nii", nifti1_header({32767, 32767, 32767}, DT_FLOAT32, 32, {1, 1, 1}, ByteOrder::little));
  EXPECT_CONTAINS(load_error(big), "more than the 16 GiB limit");
}

TEST(BadInput, ZeroOrNegativeSpacing) {
  TempDir dir;
  EXPECT_CONTAINS(load_error(write_file(dir / "z.nrrd", nrrd_u16("spacings: 1 0 1\n", 16))), "spacing 1 0 1: each must be a finite number > 0");
  EXPECT_CONTAINS(load_error(write_file(dir / "n.nrrd", nrrd_u16("spacings: 1 -2 1\n", 16))), "spacing 1 -2 1");
  EXPECT_CONTAINS(load_error(write_file(dir / "d.nrrd", nrrd_u16("space directions: (1,0,0) (0,0,0) (0,0,1)\n", 16))), "spacing 1 0 1");
  fs::path mha = write_file(dir / "s.mha", "NDims = 3\nDimSize = 1 1 1\nElementType = MET_UCHAR\nElementSpacing = 1 1 -0.5\n"
                                           "ElementDataFile = LOCAL\nA");
  EXPECT_CONTAINS(load_error(mha), "spacing 1 1 -0.5");
  fs::path nii = write_file(dir / "s.nii", nifti1_header({1, 1, 1}, DT_UINT8, 8, {1, 0, 1}, ByteOrder::little) + "A");
  EXPECT_CONTAINS(load_error(nii), "s.nii: spacing (pixdim) 1 0 1: each must be a finite number > 0");
  write_file(dir / "s.raw", "A");
  write_file(dir / "s.raw.json", R"({"dims": [1, 1, 1], "type": "uint8", "spacing": [1, 1, 0]})");
  EXPECT_CONTAINS(load_error(dir / "s.raw"), "spacing 1 1 0");
}

TEST(BadInput, UnsupportedTypesAndEncodings) {
  TempDir dir;
  auto nrrd = [&](const std::string& fields) {
    return load_error(write_file(dir / "u.nrrd", nrrd_header("dimension: 3\nsizes: 1 1 1\nendian: little\n" + fields) + "ABCDEFGH"));
  };
  EXPECT_CONTAINS(nrrd("type: int64\nencoding: raw\n"), "voxel type int64 is not supported");
  EXPECT_CONTAINS(nrrd("type: block\nencoding: raw\n"), "voxel type \"block\" is not supported");
  EXPECT_CONTAINS(nrrd("type: uint8\nencoding: bzip2\n"), "encoding \"bzip2\" is not supported");
  EXPECT_CONTAINS(nrrd("type: uint16\nencoding: ascii\n"), "encoding \"ascii\" is not supported");
  fs::path mha = write_file(dir / "u.mha", "NDims = 3\nDimSize = 1 1 1\nElementType = MET_LONG_LONG\nElementDataFile = LOCAL\nABCDEFGH");
  EXPECT_CONTAINS(load_error(mha), "voxel type int64 is not supported");
  // int32 is read (as exact float32): 'ABCD' little-endian is 0x44434241, beyond 2^24.
  fs::path int32 = write_file(dir / "i.mha", "NDims = 3\nDimSize = 1 1 1\nElementType = MET_INT\nElementDataFile = LOCAL\nABCD");
  EXPECT_CONTAINS(load_error(int32), "i.mha: voxel (0, 0, 0) is 1145258561, which float32");
  fs::path nii = write_file(dir / "u.nii", nifti1_header({1, 1, 1}, DT_COMPLEX64, 64, {1, 1, 1}, ByteOrder::little) + "ABCDEFGH");
  EXPECT_CONTAINS(load_error(nii), "u.nii: ");
  fs::path rgb = write_file(dir / "c.mha", "NDims = 3\nDimSize = 1 1 1\nElementType = MET_UCHAR\nElementNumberOfChannels = 3\n"
                                           "ElementDataFile = LOCAL\nABC");
  EXPECT_CONTAINS(load_error(rgb), "ElementNumberOfChannels 3: Strata reads one channel");
}

TEST(BadInput, CorruptGzipAndZlib) {
  TempDir dir;
  std::string gz = gzip_bytes(std::string(4096, '\7'));
  for (std::size_t i = 12; i < gz.size() - 8; ++i) gz[i] = char(gz[i] ^ 0x5a);
  fs::path nrrd = write_file(dir / "g.nrrd", nrrd_header("type: uint8\ndimension: 3\nsizes: 16 16 16\nencoding: gzip\n") + gz);
  EXPECT_CONTAINS(load_error(nrrd), "g.nrrd: corrupt gzip data: ");
  fs::path nii = write_file(dir / "g.nii.gz", gz);
  EXPECT_CONTAINS(load_error(nii), "g.nii.gz: corrupt gzip data");
  fs::path mha = write_file(dir / "z.mha", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nCompressedData = True\n"
                                           "ElementDataFile = LOCAL\nnot zlib at all");
  EXPECT_CONTAINS(load_error(mha), "z.mha: corrupt zlib data: incorrect header check");
}

TEST(BadInput, MissingFilesAndDetachedData) {
  TempDir dir;
  fs::path nhdr = write_file(dir / "m.nhdr", nrrd_header("type: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: gone.raw\n"));
  EXPECT_EQ(load_error(nhdr), nhdr.string() + ": data file " + (dir / "gone.raw").string() + ": cannot open volume file: no such file");
  fs::path mhd = write_file(dir / "m.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n");
  EXPECT_CONTAINS(load_error(mhd), "m.mhd: data file " + (dir / "gone.raw").string() + ": cannot open volume file");
  EXPECT_EQ(load_error(dir / "none.nii.gz"), (dir / "none.nii.gz").string() + ": cannot open volume file: no such file");
  EXPECT_CONTAINS(error_of([&] { make_volume(scene_for(dir.path(), R"({"file": "nowhere.nrrd"})")); }),
                  "nowhere.nrrd: cannot open volume file");
}

TEST(BadInput, NanAndInfVoxelsUnlessTheyAreTheFillValue) {
  TempDir dir;
  std::vector<float> values(8, 1.0f);
  values[5] = std::numeric_limits<float>::infinity();
  fs::path inf = write_file(dir / "i.nrrd", nrrd_header("type: float\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\n") +
                                                encode(values, ByteOrder::big));
  EXPECT_EQ(load_error(inf), inf.string() + ": voxel (1, 0, 1) is +Inf; Strata rejects non-finite voxels");
  std::vector<double> d(8, 2.0);
  d[2] = std::nan("");
  fs::path nan = write_file(dir / "n.nrrd", nrrd_header("type: double\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: gzip\n") +
                                                gzip_bytes(encode(d, ByteOrder::little)));
  EXPECT_EQ(load_error(nan), nan.string() + ": voxel (0, 1, 0) is NaN; Strata rejects non-finite voxels");
  d[2] = 1e300;
  write_file(nan, nrrd_header("type: double\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n") + encode(d, ByteOrder::little));
  EXPECT_CONTAINS(load_error(nan), "voxel (0, 1, 0) is 1e+300, beyond the float32 range");
}

TEST(BadInput, MalformedHeaders) {
  TempDir dir;
  auto nrrd = [&](const std::string& text) { return load_error(write_file(dir / "m.nrrd", text)); };
  EXPECT_CONTAINS(nrrd("NRRD0004\ntype: uint8\ntype: uint8\n\n"), "field \"type\" appears twice");
  EXPECT_CONTAINS(nrrd("NRRD0004\nno colon here\n\n"), "header line 2 is not \"field: value\"");
  EXPECT_CONTAINS(nrrd("NRRD0004\ntype: uint8\nsizes: 1 1 1\nencoding: raw\n\n"), "the header has no \"dimension\" field");
  EXPECT_CONTAINS(nrrd("NRRD0004\ntype: uint16\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\nAB"), "no \"endian\" field");
  EXPECT_CONTAINS(nrrd("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n"), "no blank line ends the header");
  EXPECT_CONTAINS(nrrd("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\ndata file: f%03d.raw 1 3 1\n"),
                  "lists and patterns of data files are not supported");
  EXPECT_CONTAINS(nrrd(std::string("NRRD0004\ntype: uint8\0\n\n", 23)), "the header is not text (a NUL byte in line 2)");
  std::string huge = "NRRD0004\n# " + std::string(std::size_t(1) << 21, 'x');
  EXPECT_CONTAINS(nrrd(huge), "no end of the header in its first 1048576 bytes");
  fs::path side = write_file(dir / "b.raw", "A");
  write_file(dir / "b.raw.json", "{\"dims\": [1, 1");
  EXPECT_CONTAINS(load_error(side), "b.raw.json: invalid JSON");
}

}  // namespace
}  // namespace strata
