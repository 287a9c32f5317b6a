#pragma once
// Volume files in the formats Strata reads (docs/formats.md). Every reader fills one description,
// VolumeFileInfo, from its header: dims, types, spacing, declared value range and fill value, and
// where the voxels sit in the file (which file, encoding, byte order, byte offset), so that a later
// reader can fetch bricks of an uncompressed file by offset without parsing the header again. One
// loader then reads the voxels that a description points to.
//
// Errors are InputError (core/errors.hpp), one line that names the file the scene named and the problem.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/volume.hpp"

namespace strata {

struct VolumeSource;

enum class FileFormat { raw, raw_sidecar, nrrd, nifti, metaimage, netcdf, invesalius, dicom };
enum class ByteOrder { little, big };
// raw: the bytes as they are. gzip and zlib: one compressed stream, read from its start (an offset
// counts decompressed bytes). netcdf: the NetCDF library reads the variable (netCDF-4 files are chunked
// and compressed through HDF5; a brick reader uses nc_get_vara with the same start and count).
// dicom: GDCM decodes each slice file (DataLocation::slices).
enum class Encoding { raw, gzip, zlib, netcdf, dicom };
// On-disk voxel types. Volumes hold VoxelType: float64 is read as float32, and so are int32 and
// uint32 (exactly: a voxel beyond +-2^24, which float32 cannot hold, is refused, naming it); the
// 64-bit integers are rejected with a clear error.
enum class StoredType { uint8, int8, uint16, int16, uint32, int32, uint64, int64, float32, float64 };

std::string to_string(FileFormat format);
std::string to_string(Encoding encoding);
std::string to_string(StoredType type);
std::size_t stored_size(StoredType type);
// The in-memory type a stored type is read as, if Strata renders it.
std::optional<VoxelType> voxel_type_for(StoredType type);

// Where one time step's voxels are: x fastest, then y, then z, in `byte_order`.
struct DataLocation {
  std::filesystem::path file;        // the header file itself, or a detached data file
  Encoding encoding = Encoding::raw;
  ByteOrder byte_order = ByteOrder::little;
  std::uint64_t stream_start = 0;    // where the data stream begins in `file` (after an attached header)
  std::uint64_t offset = 0;          // bytes of the (decompressed) stream before this step's first voxel
  // The exact length of the (decompressed) stream, where the format says the data ends it; a file of
  // another length disagrees with its header. Unset inside containers (a tar member).
  std::optional<std::uint64_t> stream_bytes;
  // DICOM: the files of the slices in z order (one multi-frame file: that file alone).
  std::vector<std::filesystem::path> slices;
  // For raw encoding: the voxels are at byte stream_start + offset of `file`.
  std::uint64_t file_offset() const { return stream_start + offset; }
};

// Stored values times slope plus intercept are the file's own values, in its units: NIfTI's scl_slope
// and scl_inter, DICOM's rescale slope and intercept (Hounsfield units for CT). A scene's `range` is
// in these units; Strata keeps the stored values and folds the rescale into the value map.
struct Rescale {
  double slope = 1.0, intercept = 0.0;
  bool identity() const { return slope == 1.0 && intercept == 0.0; }
};

// Where the voxels lie in the patient, as DICOM states it (LPS, millimetres): voxel (i, j, k) is at
// origin + directions * (spacing * (i, j, k)), directions' columns the unit index axes. Recorded and
// shown (`strata info`); the renderer works in the volume's own axes.
struct PatientPose {
  glm::dvec3 origin{0.0};
  glm::dmat3 directions{1.0};
};

struct VolumeFileInfo {
  FileFormat format = FileFormat::raw;
  std::filesystem::path file;        // the file the scene named (for a series, the chosen step's file)
  glm::ivec3 dims{0};
  StoredType stored_type = StoredType::uint8;
  VoxelType type = VoxelType::uint8;  // in memory
  glm::dvec3 spacing{1.0};
  bool has_spacing = false;           // the header gives spacing (a raw file without a sidecar does not)
  std::optional<glm::dvec2> value_range;  // declared by the header (e.g. NIfTI cal_min/cal_max), rescaled units
  Rescale rescale;                        // slope > 0, both finite (the readers check)
  std::string units;                      // of the rescaled values, where the file says: "HU" for CT
  std::optional<PatientPose> patient;     // DICOM
  std::optional<double> fill_value;       // voxels holding it are empty (docs/formats.md)
  int time_steps = 1;
  int time_step = 0;                  // the step `data` points to
  int file_step = 0;                  // that step within `file` (0 in a series: one step per file)
  std::uint64_t time_step_bytes = 0;  // stride between steps in the stream (raw, gzip, zlib)
  std::vector<std::filesystem::path> series;  // a series of files, one per step; empty otherwise
  std::string variable;               // NetCDF: the variable read
  // Axes stored against the world's (a NetCDF depth axis, or coordinates that decrease): voxel index k
  // along a flipped axis holds file index dims - 1 - k, so that x, y, z point east, north and up.
  glm::bvec3 flipped{false};
  DataLocation data;
  std::vector<std::string> warnings;  // said once per load, printed by the app

  std::uint64_t step_bytes() const { return volume_bytes(dims, type) / voxel_size(type) * stored_size(stored_type); }
};

// What a scene asks of a file beyond its name.
struct VolumeFileRequest {
  std::string variable;   // NetCDF: empty picks the only 3D (or 4D) variable
  int time_step = 0;
  std::optional<glm::ivec3> dims;   // a raw file described by the scene
  std::optional<VoxelType> type;
};

// A headerless little-endian file of dims voxels of `type`, as a scene's "dims" and "type" describe it.
VolumeFileInfo raw_file_info(const std::filesystem::path& file, glm::ivec3 dims, VoxelType type);

// The format a file name implies, if any (.nrrd, .nhdr, .nii, .nii.gz, .mha, .mhd, .nc, .inv3).
std::optional<FileFormat> format_from_name(const std::filesystem::path& file);

// Reads the header (no voxels) of `file`: the format by extension, checked by magic bytes; a raw file
// is described by request.dims/type or a sidecar `<file>.json`; a directory or a name with `*` is a
// series of files, one per time step. The description points at request.time_step.
VolumeFileInfo read_volume_file_info(const std::filesystem::path& file, const VolumeFileRequest& request);

// Reads the voxels `info` points to into a Volume with info's dims, type and spacing. Float data maps
// `range` (or the header's, or the data's own min and max) to [0, 1]; integer data maps `range`, if
// given, and else its type's full range. `range` is in the file's rescaled units (Rescale); fill
// voxels are made empty; other NaN or Inf voxels are an error.
Volume read_volume_file(const VolumeFileInfo& info, std::optional<glm::dvec2> range);

// A range of the file's rescaled values as the stored values that hold them, and back: what a
// scene's range (in HU, say) is on the voxels Strata keeps.
glm::dvec2 stored_range(const VolumeFileInfo& info, glm::dvec2 rescaled);
std::optional<glm::dvec2> stored_range(const VolumeFileInfo& info, std::optional<glm::dvec2> rescaled);
glm::dvec2 rescaled_range(const VolumeFileInfo& info, glm::dvec2 stored);

// A scene's file volume: header, voxels, and the scene's spacing over the header's (with a warning in
// Volume::warnings when they differ). scene_spacing is used where the file gives none.
Volume load_volume_file(const VolumeSource& source, glm::dvec3 scene_spacing, bool spacing_from_scene);

// The header of a scene's file volume (what load_volume_file reads first), with the scene's
// requests checked against it.
VolumeFileInfo volume_file_info(const VolumeSource& source);
// A mirrored pose (a left-handed `patient`) made a rotation by reading x reversed (`flipped`);
// nothing for a right-handed pose or none. Called for a scene whose camera is in patient space.
void make_right_handed(VolumeFileInfo& info);
// The scene's spacing over the header's, as load_volume_file applies it.
void apply_scene_spacing(Volume& volume, const VolumeFileInfo& info, glm::dvec3 scene_spacing, bool spacing_from_scene);

}  // namespace strata
