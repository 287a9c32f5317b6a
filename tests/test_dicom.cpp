// DICOM series written here by GDCM (the library Strata reads them with, writing through its own
// ImageWriter), read back: slices ordered by position along the normal whatever their names, the
// spacing from the positions, the rescale to HU, the pose; every broken series refused with its
// reason; and the same series converted by dcm2niix (an independent reader) gives the same HU at the
// same patient positions.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gdcmAttribute.h>
#include <gdcmImageWriter.h>
#include <gdcmMediaStorage.h>
#include <gdcmReader.h>
#include <gdcmWriter.h>
#include <gdcmUIDGenerator.h>
#include <gtest/gtest.h>

#include "temp_dir.hpp"
#include "test_files.hpp"

#include <strata/core/volume.hpp>
#include <strata/io/patient_camera.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/io/volume_file.hpp>
#include <nlohmann/json.hpp>
#include <strata/core/scene.hpp>
#include <strata/core/camera.hpp>
#include <strata/core/image_difference.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/render/ray_caster.hpp>
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;
using testing::error_of;
using testing::TempDir;
using testing::write_file;

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

// A CT series: `slices` slices of columns x rows uint16 stored values (HU + 1024, rescale intercept
// -1024), in the plane of `row` and `column`, stepping `step` along the normal (plus `shift` within
// the plane per slice: a gantry tilt). Files are named in the reverse of their position order.
struct Series {
  int columns = 6, rows = 5, slices = 4;
  glm::dvec3 row{1, 0, 0}, column{0, 1, 0}, origin{-10, 20, 30};
  glm::dvec2 pixel_spacing{0.8, 0.6};  // between rows, between columns (DICOM's order)
  double step = 2.5;
  glm::dvec3 shift{0.0};
  std::string series_uid = "1.2.826.0.1.3680043.2.1125.1.1";
  // The HU of voxel (x, y, z), z in position order.
  static std::int16_t hu(int x, int y, int z) { return std::int16_t(-1000 + 100 * x + 37 * y + 450 * z); }
  glm::dvec3 normal() const { return glm::cross(row, column); }
  glm::dvec3 position(int z) const { return origin + double(z) * (step * normal() + shift); }
};

void write_slice(const fs::path& file, const Series& s, int z) {
  gdcm::ImageWriter writer;
  gdcm::Image& image = writer.GetImage();
  image.SetNumberOfDimensions(2);
  image.SetDimension(0, unsigned(s.columns));
  image.SetDimension(1, unsigned(s.rows));
  image.SetPixelFormat(gdcm::PixelFormat::UINT16);
  image.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
  image.SetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
  image.SetSpacing(0, s.pixel_spacing.y);
  image.SetSpacing(1, s.pixel_spacing.x);
  const glm::dvec3 p = s.position(z);
  const double origin[3] = {p.x, p.y, p.z};
  image.SetOrigin(origin);
  const double cosines[6] = {s.row.x, s.row.y, s.row.z, s.column.x, s.column.y, s.column.z};
  image.SetDirectionCosines(cosines);
  image.SetIntercept(-1024.0);
  image.SetSlope(1.0);
  std::vector<std::uint16_t> pixels;
  for (int y = 0; y < s.rows; ++y)
    for (int x = 0; x < s.columns; ++x) pixels.push_back(std::uint16_t(Series::hu(x, y, z) + 1024));
  gdcm::DataElement data(gdcm::Tag(0x7fe0, 0x0010));
  data.SetByteValue(reinterpret_cast<const char*>(pixels.data()), std::uint32_t(pixels.size() * 2));
  image.SetDataElement(data);
  gdcm::DataSet& ds = writer.GetFile().GetDataSet();
  gdcm::Attribute<0x0008, 0x0016> sop_class = {gdcm::MediaStorage::GetMSString(gdcm::MediaStorage::CTImageStorage)};
  ds.Replace(sop_class.GetAsDataElement());
  gdcm::UIDGenerator uids;
  gdcm::Attribute<0x0008, 0x0018> sop_instance = {uids.Generate()};
  ds.Replace(sop_instance.GetAsDataElement());
  gdcm::Attribute<0x0008, 0x0060> modality = {"CT"};
  ds.Replace(modality.GetAsDataElement());
  gdcm::Attribute<0x0020, 0x000d> study = {"1.2.826.0.1.3680043.2.1125.1"};
  ds.Replace(study.GetAsDataElement());
  gdcm::Attribute<0x0020, 0x000e> series = {s.series_uid.c_str()};
  ds.Replace(series.GetAsDataElement());
  gdcm::Attribute<0x0020, 0x0013> instance = {z + 1};
  ds.Replace(instance.GetAsDataElement());
  // One study date and time for every slice: GDCM stamps the time of writing, and dcm2niix splits a
  // series whose slices disagree on it.
  gdcm::Attribute<0x0008, 0x0020> study_date = {"20261218"};
  ds.Replace(study_date.GetAsDataElement());
  gdcm::Attribute<0x0008, 0x0030> study_time = {"120000"};
  ds.Replace(study_time.GetAsDataElement());
  gdcm::Attribute<0x0008, 0x0070> manufacturer = {"Strata tests"};
  ds.Replace(manufacturer.GetAsDataElement());
  writer.SetFileName(file.c_str());
  if (!writer.Write()) throw std::runtime_error("GDCM cannot write " + file.string());
  // GDCM writes a 2-D image's position without its z: the position is set again, whole.
  gdcm::Reader reader;
  reader.SetFileName(file.c_str());
  if (!reader.Read()) throw std::runtime_error("GDCM cannot read back " + file.string());
  gdcm::Attribute<0x0020, 0x0032> position = {{p.x, p.y, p.z}};
  reader.GetFile().GetDataSet().Replace(position.GetAsDataElement());
  gdcm::Writer rewrite;
  rewrite.SetFile(reader.GetFile());
  rewrite.SetFileName(file.c_str());
  if (!rewrite.Write()) throw std::runtime_error("GDCM cannot write " + file.string());
}

fs::path write_series(const fs::path& folder, const Series& s, std::vector<int> slices = {}) {
  fs::create_directories(folder);
  if (slices.empty())
    for (int z = 0; z < s.slices; ++z) slices.push_back(z);
  for (int z : slices) write_slice(folder / ("im" + std::to_string(100 - z) + ".dcm"), s, z);
  return folder;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Volume load(const fs::path& path) { return read_volume_file(read_volume_file_info(path, {}), std::nullopt); }

std::int64_t stored(const Volume& v, int x, int y, int z) {
  std::uint16_t value;
  std::memcpy(&value, v.voxels().data() + 2 * v.index(std::size_t(x), std::size_t(y), std::size_t(z)), 2);
  return value;
}

// An oblique series: rotated 30 degrees about x, then 20 about z.
Series oblique() {
  Series s;
  const double a = 30.0 * 3.14159265358979323846 / 180.0, b = 20.0 * 3.14159265358979323846 / 180.0;
  const glm::dvec3 column(0, std::cos(a), std::sin(a));
  s.row = glm::dvec3(std::cos(b), std::sin(b), 0.0);
  s.column = glm::normalize(column - glm::dot(column, s.row) * s.row);
  return s;
}

TEST(Dicom, ASeriesIsOrderedByPositionWithItsSpacingRescaleAndPose) {
  TempDir dir;
  const Series s = oblique();
  const VolumeFileInfo info = read_volume_file_info(write_series(dir / "ct", s), {});
  EXPECT_EQ(info.format, FileFormat::dicom);
  EXPECT_EQ(info.dims, glm::ivec3(6, 5, 4));
  EXPECT_EQ(info.stored_type, StoredType::uint16);
  EXPECT_NEAR(info.spacing.x, 0.6, 1e-9);
  EXPECT_NEAR(info.spacing.y, 0.8, 1e-9);
  EXPECT_NEAR(info.spacing.z, 2.5, 1e-6);
  EXPECT_EQ(info.rescale.intercept, -1024.0);
  EXPECT_EQ(info.units, "HU");
  ASSERT_TRUE(info.patient);
  EXPECT_LT(glm::length(info.patient->origin - s.origin), 1e-4);
  EXPECT_LT(glm::length(info.patient->directions[2] - s.normal()), 1e-4);
  const Volume v = read_volume_file(info, glm::dvec2(-1000, 1000));
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 6; ++x) {
        ASSERT_EQ(stored(v, x, y, z) - 1024, Series::hu(x, y, z)) << x << " " << y << " " << z;
        ASSERT_NEAR(v.normalized(std::size_t(x), std::size_t(y), std::size_t(z)), (Series::hu(x, y, z) + 1000) / 2000.0,
                    1e-12);
      }
}

TEST(Dicom, BrokenSeriesAreRefusedWithTheirReason) {
  TempDir dir;
  const Series s;
  EXPECT_CONTAINS(error_of([&] { load(write_series(dir / "gap", s, {0, 1, 3})); }),
                  "gap: uneven slice spacing: ");
  EXPECT_CONTAINS(error_of([&] { load(write_series(dir / "one", s, {2})); }),
                  "one: a DICOM series of one slice is an image, not a volume");
  Series tilted = s;
  tilted.shift = {0.0, 0.4, 0.0};
  EXPECT_CONTAINS(error_of([&] { load(write_series(dir / "tilt", tilted)); }), "(a gantry tilt of");
  Series other = s;
  other.series_uid = "1.2.826.0.1.3680043.2.1125.1.2";
  write_series(dir / "two", s);
  write_slice(dir / "two" / "other.dcm", other, 0);
  EXPECT_CONTAINS(error_of([&] { load(dir / "two"); }), "two: 2 DICOM series in one folder; give a folder of one series");
  Series wide = s;
  wide.columns = 7;
  write_series(dir / "mixed", s);
  write_slice(dir / "mixed" / "wide.dcm", wide, 9);
  EXPECT_CONTAINS(error_of([&] { load(dir / "mixed"); }), "wide.dcm: its size (Rows, Columns) differs");
  write_series(dir / "same", s);
  write_slice(dir / "same" / "again.dcm", s, 1);
  EXPECT_CONTAINS(error_of([&] { load(dir / "same"); }), "lie at the same position along the slice normal");
  // A file cut short inside its pixel data: GDCM reads it without an error, Strata does not.
  write_series(dir / "cut", s);
  fs::resize_file(dir / "cut" / "im99.dcm", fs::file_size(dir / "cut" / "im99.dcm") - 20);
  EXPECT_CONTAINS(error_of([&] { load(dir / "cut"); }), "im99.dcm: element (7FE0,0010) at byte 874 declares 60 bytes, more than the file holds");
}

// The stored value of voxel i of `v` (uint16, int16 or float32) through `info`'s rescale: HU.
double rescaled(const Volume& v, const VolumeFileInfo& info, glm::ivec3 i) {
  const std::size_t n = v.index(std::size_t(i.x), std::size_t(i.y), std::size_t(i.z));
  double raw = 0.0;
  if (v.type == VoxelType::float32) raw = reinterpret_cast<const float*>(v.voxels().data())[n];
  else if (v.type == VoxelType::int16) raw = reinterpret_cast<const std::int16_t*>(v.voxels().data())[n];
  else raw = reinterpret_cast<const std::uint16_t*>(v.voxels().data())[n];
  return raw * info.rescale.slope + info.rescale.intercept;
}

// dcm2niix (Debian's, an independent converter) turns the oblique series into NIfTI; both give the
// same HU at the same patient position, and the same image from one camera in patient coordinates
// (dcm2niix writes a mirrored pose, which the scene reads with x reversed). NIfTI is RAS, DICOM LPS.
TEST(Dicom, Dcm2niixGivesTheSameHuAtTheSamePositionsAndTheSameImage) {
  TempDir dir;
  const Series s = oblique();
  const fs::path folder = write_series(dir / "ct", s);
  fs::create_directories(dir / "nii");
  const std::string command = "dcm2niix -b n -z n -f ct -o '" + (dir / "nii").string() + "' '" + folder.string() +
                              "' >'" + (dir / "log").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const VolumeFileInfo dicom = read_volume_file_info(folder, {});
  const VolumeFileInfo nifti = read_volume_file_info(dir / "nii" / "ct.nii", {});
  ASSERT_TRUE(nifti.patient);
  const Volume a = read_volume_file(dicom, std::nullopt), b = read_volume_file(nifti, std::nullopt);
  glm::dmat3 b_axes = nifti.patient->directions;
  for (int c = 0; c < 3; ++c) b_axes[c] *= nifti.spacing[c];
  const glm::dmat3 b_inverse = glm::inverse(b_axes);
  for (int z = 0; z < dicom.dims.z; ++z)
    for (int y = 0; y < dicom.dims.y; ++y)
      for (int x = 0; x < dicom.dims.x; ++x) {
        const glm::dvec3 p = dicom.patient->origin + dicom.patient->directions * (dicom.spacing * glm::dvec3(x, y, z));
        const glm::dvec3 j = b_inverse * (p - nifti.patient->origin);
        const glm::ivec3 k(glm::round(j));
        ASSERT_LT(glm::length(j - glm::dvec3(k)), 1e-2) << x << " " << y << " " << z;
        ASSERT_TRUE(glm::all(glm::greaterThanEqual(k, glm::ivec3(0))) && glm::all(glm::lessThan(k, nifti.dims)))
            << x << " " << y << " " << z << " -> " << k.x << " " << k.y << " " << k.z << " of " << nifti.dims.x
            << "x" << nifti.dims.y << "x" << nifti.dims.z << "; dcm2niix said: " << read_text(dir / "log");
        ASSERT_EQ(rescaled(a, dicom, {x, y, z}), rescaled(b, nifti, k)) << x << " " << y << " " << z;
      }
  // The same image: one camera in patient coordinates, each file's pose taking it into its own
  // frame, the CPU reference rendering both. Trilinear sampling does not care which way the index
  // axes run, and the step lattice lies along the same ray from the same eye.
  const glm::dvec3 centre =
      dicom.patient->origin + dicom.patient->directions * (dicom.spacing * 0.5 * glm::dvec3(dicom.dims - 1));
  auto image_of = [&](const fs::path& file) {
    nlohmann::json j = nlohmann::json::parse(R"({"volume": {"range": [-1000, 2000]},
        "transfer_function": {"points": [[0, 0, 0, 0, 0], [0.3, 0.2, 0.5, 0.9, 0.2], [1, 1, 0.9, 0.8, 1]]},
        "camera": {"space": "LPS", "up": [0, 0, 1], "fov_y_deg": 12}, "image": {"width": 24, "height": 20},
        "render": {"step": 0.25}})");
    j["volume"]["file"] = file.string();
    const glm::dvec3 eye = centre + glm::dvec3(20, -40, 15);
    j["camera"]["eye"] = {eye.x, eye.y, eye.z};
    j["camera"]["target"] = {centre.x, centre.y, centre.z};
    const Scene scene = parse_scene(j, dir / "scene.json");
    return render_reference(make_volume(scene), scene.transfer_function, camera_rays(scene.camera, 24, 20), 24, 20,
                            scene.render);
  };
  const Image from_dicom = image_of(folder), from_nifti = image_of(dir / "nii" / "ct.nii");
  const ImageDifference d = image_difference(from_dicom, from_nifti);
  EXPECT_TRUE(d.within(1e-5)) << d.max_abs;
  float alpha = 0.0f;
  for (const glm::vec4& p : from_dicom.pixels) alpha = std::max(alpha, p.a);
  EXPECT_GT(alpha, 0.1f);  // the volume is in view
}

// A Part 10 file by hand: preamble, "DICM", a meta group naming explicit VR little endian, then
// `data_set` as given. Debian's GDCM aborts (an assert) or allocates a declared length on files like
// these; Strata refuses them first.
std::string part10(const std::string& data_set) {
  std::string syntax = "1.2.840.10008.1.2.1";
  syntax.push_back('\0');  // an even length
  std::string meta = std::string("\x02\x00\x10\x00UI", 6) + char(syntax.size()) + '\0' + syntax;
  std::string group_length = std::string("\x02\x00\x00\x00UL\x04\x00", 8) + char(meta.size()) + std::string(3, '\0');
  return std::string(128, '\0') + "DICM" + group_length + meta + data_set;
}

TEST(Dicom, FilesThatWouldStopGdcmAreRefusedFirst) {
  TempDir dir;
  auto refused = [&](const std::string& name, const std::string& data_set) {
    return error_of([&] { load(write_file(dir / name, part10(data_set))); });
  };
  EXPECT_CONTAINS(refused("meta.dcm", ""), "meta.dcm: it holds file meta information and no data set");
  // (0010,0010) PN declaring 65535 bytes; (7FE0,0010) OW declaring 4 GiB - 1.
  EXPECT_CONTAINS(refused("long.dcm", std::string("\x10\x00\x10\x00PN\xff\xff", 8) + "ab"),
                  "long.dcm: element (0010,0010) at byte 172 declares 65535 bytes, more than the file holds");
  EXPECT_CONTAINS(refused("huge.dcm", std::string("\xe0\x7f\x10\x00OW\0\0\xfe\xff\xff\xff", 12) + "abcd"),
                  "huge.dcm: element (7FE0,0010) at byte 172 declares 4294967294 bytes");
  EXPECT_CONTAINS(refused("item.dcm", std::string("\xfe\xff\x00\xe0\x00\x00\x00\x00", 8)),
                  "item.dcm: an item outside a sequence at byte 172");
  EXPECT_CONTAINS(refused("vr.dcm", std::string("\x10\x00\x10\x00U1\x02\x00" "ab", 10)),
                  "vr.dcm: element (0010,0010) at byte 172 has no known value representation");
}

// pydicom's test files (tests/data-requirements.txt, sha256-pinned, installed by scripts/setup.sh).
fs::path pydicom_file(const std::string& name) {
  const fs::path dir = STRATA_PYDICOM_DATA;
  if (dir.empty() || !fs::exists(dir / name))
    throw std::runtime_error("pydicom-data is missing (" + (dir / name).string() + "): run scripts/setup.sh");
  return dir / name;
}

// One enhanced MR (10 frames of 64 x 64 uint16) in five transfer syntaxes: GDCM decodes each to the
// same voxels, which Strata reads as one multi-frame volume.
TEST(DicomFiles, AnEnhancedMrInEveryTransferSyntaxGivesTheSameVolume) {
  const Volume plain = load(pydicom_file("emri_small.dcm"));
  EXPECT_EQ(plain.dims, glm::ivec3(64, 64, 10));
  EXPECT_EQ(plain.type, VoxelType::uint16);
  ASSERT_TRUE(plain.file_info && plain.file_info->patient);
  bool varies = false;
  for (std::size_t i = 1; i < plain.voxel_count(); ++i) varies = varies || plain.normalized(i) != plain.normalized(0);
  EXPECT_TRUE(varies);
  for (const char* name : {"emri_small_RLE.dcm", "emri_small_big_endian.dcm", "emri_small_jpeg_2k_lossless.dcm",
                           "emri_small_jpeg_ls_lossless.dcm"}) {
    const Volume other = load(pydicom_file(name));
    ASSERT_EQ(other.dims, plain.dims) << name;
    EXPECT_TRUE(std::equal(plain.voxels().begin(), plain.voxels().end(), other.voxels().begin(), other.voxels().end()))
        << name;
  }
  EXPECT_CONTAINS(error_of([&] { load(pydicom_file("emri_small_jpeg_2k_lossless_too_short.dcm")); }),
                  "emri_small_jpeg_2k_lossless_too_short.dcm: ");
}

// An enhanced CT: its rescale makes a range in HU, and its frames step against the normal.
TEST(DicomFiles, AnEnhancedCtComesInHu) {
  const VolumeFileInfo info = read_volume_file_info(pydicom_file("eCT_Supplemental.dcm"), {});
  EXPECT_EQ(info.dims, glm::ivec3(512, 512, 2));
  EXPECT_EQ(info.units, "HU");
  EXPECT_EQ(info.rescale.intercept, -1024.0);
  EXPECT_NEAR(info.spacing.z, 10.0, 1e-9);
  ASSERT_TRUE(info.patient);
  EXPECT_LT(glm::determinant(info.patient->directions), 0.0);  // (-1, 0, 0), (0, 1, 0) and back along z
  const Volume v = read_volume_file(info, glm::dvec2(-1024.0, 3071.0));
  EXPECT_EQ(v.integer_range, glm::dvec2(0.0, 4095.0));  // the HU window as stored values
}

// camera.space: a point given in patient coordinates lands where that point of the patient is in the
// volume's frame. The patient position of voxel (i, j, k) is built here from the slice's own
// ImagePositionPatient and direction cosines, not from Strata's pose.
TEST(Dicom, ACameraInPatientCoordinatesSeesThePatientAsTheyLay) {
  TempDir dir;
  const Series s = oblique();
  const fs::path folder = write_series(dir / "ct", s);
  const glm::ivec3 voxel(4, 1, 2);
  const glm::dvec3 in_patient = s.position(voxel.z) + double(voxel.x) * s.pixel_spacing.y * s.row +
                                double(voxel.y) * s.pixel_spacing.x * s.column;
  const glm::dvec3 extent(6 * 0.6, 5 * 0.8, 4 * 2.5);
  const glm::dvec3 in_volume = -0.5 * extent + (glm::dvec3(voxel) + 0.5) * glm::dvec3(0.6, 0.8, 2.5);
  const glm::dvec3 eye = in_patient + glm::dvec3(0, -300, 40);
  auto scene_with = [&](const std::string& space, glm::dvec3 e, glm::dvec3 t, glm::dvec3 up) {
    const std::string text = R"({"volume": {"file": ")" + folder.string() + R"("}, "camera": {"space": ")" + space +
                             R"(", "eye": [)" + std::to_string(e.x) + "," + std::to_string(e.y) + "," +
                             std::to_string(e.z) + R"(], "target": [)" + std::to_string(t.x) + "," +
                             std::to_string(t.y) + "," + std::to_string(t.z) + R"(], "up": [)" +
                             std::to_string(up.x) + "," + std::to_string(up.y) + "," + std::to_string(up.z) + "]}}";
    return parse_scene(nlohmann::json::parse(text), dir / "scene.json");
  };
  const Scene lps = scene_with("LPS", eye, in_patient, {0, 0, 1});
  EXPECT_LT(glm::length(lps.camera.target - in_volume), 1e-4);
  EXPECT_NEAR(glm::length(lps.camera.eye - lps.camera.target), glm::length(eye - in_patient), 1e-6);  // rigid
  EXPECT_LT(glm::length(lps.camera.up - glm::transpose(glm::dmat3(s.row, s.column, s.normal())) * glm::dvec3(0, 0, 1)),
            1e-6);
  // RAS is LPS with x and y turned around.
  auto ras = [](glm::dvec3 p) { return glm::dvec3(-p.x, -p.y, p.z); };
  const Scene in_ras = scene_with("RAS", ras(eye), ras(in_patient), {0, 0, 1});
  EXPECT_LT(glm::length(in_ras.camera.eye - lps.camera.eye), 1e-6);
  EXPECT_LT(glm::length(in_ras.camera.target - lps.camera.target), 1e-6);
}

// Sort-last on an oblique series seen from patient coordinates: N devices equal one, as on any
// volume (the pose moves the camera; bricks, order and compositing work in the volume's frame).
TEST(Dicom, AnObliqueSeriesOnNDevicesEqualsOneDevice) {
  TempDir dir;
  Series s = oblique();
  s.columns = 24, s.rows = 20, s.slices = 12;
  const fs::path folder = write_series(dir / "ct", s);
  const VolumeFileInfo info = read_volume_file_info(folder, {});
  const glm::dvec3 centre = info.patient->origin + info.patient->directions * (info.spacing * 0.5 * glm::dvec3(info.dims - 1));
  nlohmann::json j = nlohmann::json::parse(R"({"volume": {"range": [-1000, 8000]},
      "transfer_function": {"points": [[0, 0, 0, 0, 0], [0.4, 0.2, 0.5, 0.9, 0.05], [1, 1, 0.9, 0.8, 0.3]]},
      "camera": {"space": "LPS", "up": [0, 0, 1], "fov_y_deg": 30}, "image": {"width": 33, "height": 29},
      "render": {"step": 0.3, "ert_transmittance": 0}})");
  j["volume"]["file"] = folder.string();
  for (const glm::dvec3 offset : {glm::dvec3(20, -40, 15), glm::dvec3(-30, 5, -25), glm::dvec3(0.5, 0.5, 60)}) {
    const glm::dvec3 eye = centre + offset;
    j["camera"]["eye"] = {eye.x, eye.y, eye.z};
    j["camera"]["target"] = {centre.x, centre.y, centre.z};
    const Scene scene = parse_scene(j, dir / "scene.json");
    const Volume volume = make_volume(scene);
    RayCaster one(testing::test_device(), volume, scene.transfer_function);
    const Image single = one.render(camera_rays(scene.camera, scene.width, scene.height), scene.width, scene.height,
                                    scene.render);
    for (int devices : {2, 4}) {
      MultiDeviceRenderer renderer(testing::test_instance(), volume, scene.transfer_function, {devices, 1, {}});
      const ImageDifference d = image_difference(testing::composited(renderer, scene, volume), single);
      EXPECT_TRUE(d.within(1e-5)) << devices << " devices: " << d.max_abs;
    }
  }
}

TEST(Dicom, PatientCoordinatesNeedARotationPose) {
  TempDir dir;
  write_file(dir / "v.raw", std::string(8, 'a'));
  const std::string raw = R"({"volume": {"file": ")" + (dir / "v.raw").string() +
                          R"(", "dims": [2, 2, 2]}, "camera": {"space": "LPS"}})";
  EXPECT_CONTAINS(error_of([&] { parse_scene(nlohmann::json::parse(raw), dir / "s.json"); }),
                  "camera.space: " + (dir / "v.raw").string() + " states no pose in patient space (raw)");
  EXPECT_CONTAINS(error_of([&] {
                    parse_scene(nlohmann::json::parse(R"({"volume": {"generator": "sphere", "dims": [2, 2, 2]},
                                                          "camera": {"space": "RAS"}})"),
                                dir / "s.json");
                  }),
                  "camera.space: patient coordinates need a volume file");
  EXPECT_CONTAINS(error_of([&] {
                    parse_scene(nlohmann::json::parse(R"({"volume": {"generator": "sphere", "dims": [2, 2, 2]},
                                                          "camera": {"space": "patient"}})"),
                                dir / "s.json");
                  }),
                  "camera.space: unknown \"patient\", expected volume, LPS or RAS");
  // A mirrored pose: a series whose column direction is turned around has the same normal sense
  // only if the row is too, so here a NIfTI-like left-handed pose is made by hand.
  VolumeFileInfo info;
  info.file = dir / "m.nii";
  info.dims = {2, 2, 2};
  info.patient = PatientPose{glm::dvec3(0.0), glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1))};
  EXPECT_CONTAINS(error_of([&] { camera_in_volume_frame(Camera{}, CameraSpace::lps, info, "s.json"); }),
                  "s.json: camera.space: the volume's axes are left-handed in patient space");
}

}  // namespace
}  // namespace strata
