// Inputs built to cost more than they declare: gzip and zlib bombs behind every reader that inflates,
// headers declaring more data than their compressed bytes can hold, JSON with a key twice or bytes
// after a NUL, and scenes whose numbers the ray caster's float arithmetic cannot hold. Each must be
// refused with an InputError naming the file or setting, and quickly (the bombs under a time bound).
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <zlib.h>

#include <strata/core/camera.hpp>
#include <strata/io/declared_volume.hpp>
#include <strata/core/host_memory.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/core/scene.hpp>
#include <strata/io/scene_checks.hpp>
#include <strata/io/strict_json.hpp>
#include "temp_dir.hpp"
#include "test_files.hpp"
#include <strata/io/invesalius_reader.hpp>
#include <strata/io/volume_file.hpp>
#include <strata/io/scene_file.hpp>

namespace strata {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::error_of;
using testing::gzip_bytes;
using testing::deflate_bytes;
using testing::write_file;

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

// Raw deflate of `data`, flushed to a byte boundary and not finished, so that more blocks can follow.
std::string deflate_flushed(const std::string& data) { return deflate_bytes(data, -15, Z_BEST_COMPRESSION, Z_SYNC_FLUSH); }

// A stream that inflates to `prefix` and then 2 GiB of zeros, in about 2 MB: one flushed chunk of
// 16 MiB of zeros repeated (it refers to nothing before itself). Its checksum is wrong, which only a
// reader that inflates all of it can see.
constexpr int kBombChunks = 128;
std::string bomb_stream(const std::string& prefix, bool gzip) {
  static const std::string zeros = deflate_flushed(std::string(std::size_t(16) << 20, '\0'));
  std::string out = gzip ? std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03", 10) : std::string("\x78\xda", 2);
  out += deflate_flushed(prefix);
  for (int i = 0; i < kBombChunks; ++i) out += zeros;
  out += std::string("\x03\x00", 2);                 // an empty final block
  out += std::string(gzip ? 8 : 4, '\0');             // CRC-32 and size, or Adler-32
  return out;
}

// The header of a NIfTI-1 file of dims uint8 voxels at vox_offset 352.
std::string nifti_header(glm::ivec3 dims) {
  std::string h(352, '\0');
  auto put = [&](std::size_t at, auto value) { std::memcpy(h.data() + at, &value, sizeof value); };
  put(0, std::int32_t(348));
  put(40, std::int16_t(3));
  for (int i = 0; i < 3; ++i) put(42 + 2 * std::size_t(i), std::int16_t(dims[i]));
  for (int i = 4; i < 8; ++i) put(40 + 2 * std::size_t(i), std::int16_t(1));
  put(70, std::int16_t(2));  // DT_UINT8
  put(72, std::int16_t(8));
  for (int i = 0; i < 4; ++i) put(76 + 4 * std::size_t(i), 1.0f);
  put(108, 352.0f);
  std::memcpy(h.data() + 344, "n+1\0", 4);
  return h;
}

std::string read_error(const fs::path& file) {
  return error_of([&] { read_volume_file(read_volume_file_info(file, {}), std::nullopt); });
}

// The readers' answer to a bomb, and how long it took.
std::pair<std::string, double> timed_read_error(const fs::path& file) {
  auto start = std::chrono::steady_clock::now();
  std::string error = read_error(file);
  return {error, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

TEST(GzipBomb, EveryInflatingReaderStopsAtTheDeclaredSize) {
  TempDir dir;
  const std::string voxels(64, '\7');
  const std::string nrrd = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\n\n";
  const std::string mha = "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nCompressedData = True\nElementDataFile = LOCAL\n";
  write_file(dir / "side.raw.json", R"({"dims": [4, 4, 4], "type": "uint8", "encoding": "gzip"})");
  const fs::path files[] = {
      write_file(dir / "bomb.nrrd", nrrd + bomb_stream(voxels, true)),
      write_file(dir / "bomb.nii.gz", bomb_stream(nifti_header({4, 4, 4}) + voxels, true)),
      write_file(dir / "bomb.mha", mha + bomb_stream(voxels, false)),
      write_file(dir / "side.raw", bomb_stream(voxels, true)),
  };
  for (const fs::path& file : files) {
    auto [error, seconds] = timed_read_error(file);
    EXPECT_CONTAINS(error, file.string() + ": decompressed data goes on past the ");
    EXPECT_CONTAINS(error, "dims 4x4x4 of uint8 need");
    EXPECT_LT(seconds, 2.0) << file << ": 2 GiB of zeros were inflated, not 65 bytes";
  }
}

TEST(GzipBomb, LineSkipLooksForLineEndsInTheFirstMebibyteOnly) {
  TempDir dir;
  const std::string head = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\nline skip: 1\n\n";
  fs::path file = write_file(dir / "lines.nrrd", head + bomb_stream("", true));
  auto [error, seconds] = timed_read_error(file);
  EXPECT_CONTAINS(error, "lines.nrrd: line skip 1: fewer line ends in the first 1048576 bytes of the data");
  EXPECT_LT(seconds, 2.0);
}

TEST(DeclaredSize, CompressedDataTooSmallForTheHeaderIsRefusedWithoutInflating) {
  TempDir dir;
  std::string gz = gzip_bytes(nifti_header({2048, 2048, 4096}) + std::string(4096, '\1'));
  fs::path nii = write_file(dir / "claims.nii.gz", gz);
  EXPECT_CONTAINS(read_error(nii), "claims.nii.gz: a 352-byte header and dims 2048x2048x4096 of uint8 need 17179869536 "
                                   "bytes, but " + std::to_string(gz.size()) + " bytes of gzip data hold at most " +
                                   std::to_string(gz.size() * 1032));
  fs::path mha = write_file(dir / "claims.mha", "NDims = 3\nDimSize = 4096 4096 1024\nElementType = MET_UCHAR\n"
                                                "CompressedData = True\nElementDataFile = LOCAL\n" + std::string("\x78\xda", 2));
  EXPECT_CONTAINS(read_error(mha), "claims.mha: dims 4096x4096x1024 of uint8 need 17179869184 bytes, but 2 bytes of zlib");
}

TEST(HostMemory, AnImpossibleSizeIsRefusedInUnits) {
  EXPECT_GT(host_memory_available(), std::uint64_t(1) << 20);
  EXPECT_CONTAINS(error_of([] { require_host_memory(std::uint64_t(1) << 50, "v.nrrd", "dims 1x1x1 of uint8"); }),
                  "v.nrrd: dims 1x1x1 of uint8 need 1024 TiB of host memory, more than the ");
  EXPECT_NO_THROW(require_host_memory(1024, "v.nrrd", "dims 1x1x1 of uint8"));
}

TEST(StrictJson, DuplicateKeysAreNamedByTheirPath) {
  EXPECT_EQ(error_of([] { parse_strict_json(R"({"a": 1, "a": 2})", "s.json"); }), "s.json: a: appears twice in one object");
  EXPECT_EQ(error_of([] { parse_strict_json(R"({"a": {"b": [0, {"c": 1, "c": 1}]}})", "s.json"); }),
            "s.json: a.b[1].c: appears twice in one object");
  // The same key in different objects is no duplicate.
  EXPECT_NO_THROW(parse_strict_json(R"({"a": {"x": 1}, "b": {"x": 1}, "c": [{"x": 1}, {"x": 2}]})", "s.json"));
  EXPECT_EQ(error_of([] { parse_strict_json(std::string("{}\0{\"a\": 1}", 11), "s.json"); }),
            "s.json: invalid JSON: a NUL byte at byte 2");
  EXPECT_CONTAINS(error_of([] { parse_strict_json("{} {}", "s.json"); }), "s.json: invalid JSON: ");
}

TEST(StrictJson, AnInVesaliusPlistWithAKeyTwiceIsRefused) {
  std::string twice = "<plist><dict><key>spacing</key><integer>1</integer><key>spacing</key><integer>2</integer></dict></plist>";
  EXPECT_CONTAINS(error_of([&] { parse_plist(twice, "ct.inv3"); }), "ct.inv3: main.plist: key \"spacing\" appears twice");
}

Scene sphere_scene() {
  return parse_scene(nlohmann::json::parse(R"({"volume": {"generator": "sphere", "dims": [8, 8, 8]}})"), "s.json");
}

std::string scene_error(const Scene& scene, const SettingNames& names = SettingNames("s.json")) {
  return error_of([&] { check_scene_numbers(scene, declared_volume(scene), names); });
}

TEST(SceneChecks, EachProblemNamesTheSettingAsTheUserWroteIt) {
  Scene scene = sphere_scene();
  EXPECT_EQ(scene_error(scene), "(no InputError)");
  scene.render.step = 1e-9;
  EXPECT_CONTAINS(scene_error(scene), "s.json: render.step: 1e-09 is too small for this view: rays reach 9 world units");
  SettingNames flagged("s.json");
  flagged.set_by_flag("render.step", "--step");
  EXPECT_CONTAINS(scene_error(scene, flagged), "--step: 1e-09 is too small");
  EXPECT_CONTAINS(scene_error(scene, SettingNames()), "render.step: 1e-09");
  scene = sphere_scene();
  scene.camera.eye = {0.0, -1e30, 0.0};
  EXPECT_CONTAINS(scene_error(scene), "s.json: camera.eye: [0, -1e+30, 0] is beyond");
  scene.camera.eye = {0.0, -1e300, 0.0};
  EXPECT_CONTAINS(scene_error(scene), "s.json: camera.eye: [0, -1e+300, 0] is beyond");
  scene = sphere_scene();
  scene.spacing = glm::dvec3(1e-300);
  EXPECT_CONTAINS(scene_error(scene), "s.json: spacing: [1e-300, 1e-300, 1e-300] makes the volume");
  scene.spacing = glm::dvec3(1e300);
  EXPECT_CONTAINS(scene_error(scene), "s.json: spacing: [1e+300, 1e+300, 1e+300] makes the volume");
  scene = sphere_scene();
  scene.camera.projection = Projection::orthographic;
  scene.camera.ortho_height = 1e-12;
  EXPECT_CONTAINS(scene_error(scene), "s.json: camera.height: 1e-12 over 512 rows gives pixels of");
  scene.camera.ortho_height = 1e308;
  EXPECT_CONTAINS(scene_error(scene), "s.json: camera.height: 1e+308 is not a finite length");
  scene = sphere_scene();
  scene.stereo.mode = StereoMode::separate;
  scene.stereo.eye_separation = 1e300;
  EXPECT_CONTAINS(scene_error(scene), "s.json: stereo.eye_separation: 1e+300 is not a finite length");
  scene = sphere_scene();
  scene.render.ert_transmittance = std::nan("");
  EXPECT_CONTAINS(scene_error(scene), "s.json: render.ert_transmittance: nan is not in [0, 1)");
}

TEST(SceneChecks, NoMessageCarriesALongNumber) {
  Scene scene = sphere_scene();
  for (double step : {1e-9, 1e-300}) {
    scene.render.step = step;
    std::string error = scene_error(scene);
    EXPECT_LT(error.size(), 240u) << error;
    EXPECT_EQ(error.find("000000"), std::string::npos) << error;
  }
  Volume volume{glm::ivec3(8), glm::dvec3(1.0), VoxelType::uint8, {0.0, 1.0}, {}};
  std::string problem = lattice_range_problem(volume, camera_rays(Camera{}, 8, 8), 1e-9);
  EXPECT_CONTAINS(problem, "1e-09 is too small for this view: rays reach 9 world units from the eye");
}

TEST(Camera, HugeAndTinyCoordinatesKeepTheirDirection) {
  Camera camera;
  camera.eye = {0.0, -1e300, 0.0};
  EXPECT_EQ(camera_problem(camera), "");
  EXPECT_EQ(camera_rays(camera, 4, 4).direction, glm::dvec3(0.0, 1.0, 0.0));
  camera.eye = {0.0, -1e-300, 0.0};
  camera.up = {0.0, 0.0, 1e-300};
  EXPECT_EQ(camera_rays(camera, 4, 4).direction, glm::dvec3(0.0, 1.0, 0.0));
}

}  // namespace
}  // namespace strata
