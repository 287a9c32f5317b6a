#include "strata/io/volume_file.hpp"

#include <bit>
#include <cstring>
#include <memory>
#include <sstream>

#include "strata/io/dicom_reader.hpp"
#include "strata/io/file_series.hpp"
#include "strata/io/input_file.hpp"
#include "strata/io/invesalius_reader.hpp"
#include "strata/io/metaimage_reader.hpp"
#include "strata/io/netcdf_reader.hpp"
#include "strata/io/nifti_reader.hpp"
#include "strata/io/nrrd_reader.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/core/scene.hpp"
#include "strata/io/sidecar_reader.hpp"
#include "strata/io/voxel_decode.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

const char* const supported_formats =
    "Strata reads .nrrd, .nhdr, .nii, .nii.gz, .mha, .mhd, .nc, .inv3 and DICOM files and folders, and raw files described by "
    "\"dims\" and \"type\" in the scene or by a <file>.json sidecar";

bool file_exists(const std::filesystem::path& file) {
  std::error_code error;
  return std::filesystem::exists(file, error);
}

// Formats that say what they are in their first bytes; a file with an unknown extension is looked at.
std::optional<FileFormat> format_from_magic(const std::filesystem::path& file) {
  std::ifstream in = open_input_file(file, file.string(), "volume file");
  char bytes[348] = {};
  in.read(bytes, sizeof bytes);
  std::size_t got = std::size_t(in.gcount());
  if (got >= 7 && std::memcmp(bytes, "NRRD000", 7) == 0) return FileFormat::nrrd;
  if (got >= 4 && std::memcmp(bytes, "CDF", 3) == 0 && (bytes[3] == 1 || bytes[3] == 2 || bytes[3] == 5))
    return FileFormat::netcdf;
  if (got >= 8 && std::memcmp(bytes, "\x89HDF\r\n\x1a\n", 8) == 0) return FileFormat::netcdf;
  if (got >= 348 && std::memcmp(bytes + 344, "n+1", 4) == 0) return FileFormat::nifti;
  if (got >= 12 && std::memcmp(bytes + 4, "n+2\0\r\n\032\n", 8) == 0) return FileFormat::nifti;
  if (got >= 132 && std::memcmp(bytes + 128, "DICM", 4) == 0) return FileFormat::dicom;
  return std::nullopt;
}

FileFormat detect_format(const std::filesystem::path& file) {
  if (std::optional<FileFormat> format = format_from_name(file)) return *format;
  if (file_exists(sidecar_of(file))) return FileFormat::raw_sidecar;
  if (std::optional<FileFormat> format = format_from_magic(file)) return *format;
  throw InputError(file.string() + ": unknown format, and no \"dims\" and \"type\" in the scene nor a sidecar " +
                   sidecar_of(file).filename().string() + " describe it as raw; " + supported_formats);
}

VolumeFileInfo read_header(const std::filesystem::path& file, FileFormat format, const VolumeFileRequest& request) {
  if (!request.variable.empty() && format != FileFormat::netcdf)
    throw InputError(file.string() + ": volume.variable: only NetCDF files have variables, this is " + to_string(format));
  switch (format) {
    case FileFormat::nrrd: return read_nrrd_info(file);
    case FileFormat::nifti: return read_nifti_info(file);
    case FileFormat::metaimage: return read_metaimage_info(file);
    case FileFormat::netcdf: return read_netcdf_info(file, request.variable);
    case FileFormat::invesalius: return read_invesalius_info(file);
    case FileFormat::raw_sidecar: return read_sidecar_info(file);
    case FileFormat::dicom: return read_dicom_info(file);
    case FileFormat::raw: break;
  }
  throw InputError(file.string() + ": unknown volume format; " + supported_formats);
}

VolumeFileInfo read_single_info(const std::filesystem::path& file, const VolumeFileRequest& request) {
  require_input_file(file, file.string(), "volume file");
  if (request.dims) {
    if (file_exists(sidecar_of(file)))
      throw InputError(file.string() + ": both the scene (\"dims\") and the sidecar " + sidecar_of(file).string() +
                       " describe the file; remove one");
    return raw_file_info(file, *request.dims, request.type.value_or(VoxelType::uint8));
  }
  return read_header(file, detect_format(file), request);
}

[[noreturn]] void time_step_out_of_range(const std::filesystem::path& file, int step, int steps) {
  throw InputError(file.string() + ": volume.time_step " + std::to_string(step) + " is out of range: it has " +
                   std::to_string(steps) + " time step(s), 0 to " + std::to_string(steps - 1));
}

void select_time_step(VolumeFileInfo& info, int step) {
  if (step < 0 || step >= info.time_steps) time_step_out_of_range(info.file, step, info.time_steps);
  info.time_step = info.file_step = step;
  info.data.offset += std::uint64_t(step) * info.time_step_bytes;
}

// Every step of a series must be a single volume of the first step's dims and type.
void check_series_step(const VolumeFileInfo& first, const VolumeFileInfo& step) {
  if (step.time_steps != 1)
    throw InputError(step.file.string() + ": a series step holds " + std::to_string(step.time_steps) +
                     " time steps; each file of a series must hold one");
  if (step.dims != first.dims || step.stored_type != first.stored_type)
    throw InputError(step.file.string() + ": " + shape_text(step.dims, step.stored_type) + ", unlike the series' first file " +
                     first.file.string() + " (" + shape_text(first.dims, first.stored_type) + ")");
}

VolumeFileInfo read_series_info(const std::filesystem::path& file, const VolumeFileRequest& request) {
  if (request.dims) throw InputError(file.string() + ": a series of raw files needs a sidecar per file, not \"dims\"");
  std::vector<std::filesystem::path> files = series_files(file);
  int steps = int(files.size());
  if (request.time_step < 0 || request.time_step >= steps) time_step_out_of_range(file, request.time_step, steps);
  VolumeFileRequest one = request;
  one.time_step = 0;
  VolumeFileInfo first = read_single_info(files[0], one);
  check_series_step(first, first);
  VolumeFileInfo chosen = first;
  for (std::size_t i = 1; i < files.size(); ++i) {
    VolumeFileInfo step = read_single_info(files[i], one);
    check_series_step(first, step);
    if (int(i) == request.time_step) chosen = std::move(step);
  }
  chosen.series = std::move(files);
  chosen.time_steps = steps;
  chosen.time_step = request.time_step;
  return chosen;
}

std::string spacing_text(glm::dvec3 s) {
  std::ostringstream out;
  out << "[" << s.x << ", " << s.y << ", " << s.z << "]";
  return out.str();
}

}  // namespace

std::string to_string(FileFormat format) {
  switch (format) {
    case FileFormat::raw: return "raw";
    case FileFormat::raw_sidecar: return "raw with a sidecar";
    case FileFormat::nrrd: return "NRRD";
    case FileFormat::nifti: return "NIfTI";
    case FileFormat::metaimage: return "MetaImage";
    case FileFormat::netcdf: return "NetCDF";
    case FileFormat::invesalius: return "InVesalius";
    case FileFormat::dicom: return "DICOM";
  }
  return "unknown";
}

std::string to_string(Encoding encoding) {
  switch (encoding) {
    case Encoding::raw: return "raw";
    case Encoding::gzip: return "gzip";
    case Encoding::zlib: return "zlib";
    case Encoding::netcdf: return "netcdf";
    case Encoding::dicom: return "dicom";
  }
  return "unknown";
}

std::string to_string(StoredType type) {
  switch (type) {
    case StoredType::uint8: return "uint8";
    case StoredType::int8: return "int8";
    case StoredType::uint16: return "uint16";
    case StoredType::int16: return "int16";
    case StoredType::uint32: return "uint32";
    case StoredType::int32: return "int32";
    case StoredType::uint64: return "uint64";
    case StoredType::int64: return "int64";
    case StoredType::float32: return "float32";
    case StoredType::float64: return "float64";
  }
  return "unknown";
}

std::size_t stored_size(StoredType type) {
  switch (type) {
    case StoredType::uint8:
    case StoredType::int8: return 1;
    case StoredType::uint16:
    case StoredType::int16: return 2;
    case StoredType::uint32:
    case StoredType::int32:
    case StoredType::float32: return 4;
    case StoredType::uint64:
    case StoredType::int64:
    case StoredType::float64: return 8;
  }
  return 1;
}

std::optional<VoxelType> voxel_type_for(StoredType type) {
  switch (type) {
    case StoredType::uint8: return VoxelType::uint8;
    case StoredType::int8: return VoxelType::int8;
    case StoredType::uint16: return VoxelType::uint16;
    case StoredType::int16: return VoxelType::int16;
    // 32-bit integers have no filterable texture format that holds them exactly but float32, which
    // holds every integer up to 2^24 (decode_voxels refuses a voxel beyond): the same 4 bytes.
    case StoredType::uint32:
    case StoredType::int32:
    case StoredType::float32:
    case StoredType::float64: return VoxelType::float32;
    default: return std::nullopt;
  }
}

std::optional<FileFormat> format_from_name(const std::filesystem::path& file) {
  std::string name = lowercase(file.filename().string());
  auto ends_with = [&](std::string_view suffix) {
    return name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with(".nrrd") || ends_with(".nhdr")) return FileFormat::nrrd;
  if (ends_with(".nii") || ends_with(".nii.gz")) return FileFormat::nifti;
  if (ends_with(".mha") || ends_with(".mhd")) return FileFormat::metaimage;
  if (ends_with(".nc") || ends_with(".nc4") || ends_with(".cdf")) return FileFormat::netcdf;
  if (ends_with(".inv3")) return FileFormat::invesalius;
  if (ends_with(".dcm")) return FileFormat::dicom;
  return std::nullopt;
}

VolumeFileInfo raw_file_info(const std::filesystem::path& file, glm::ivec3 dims, VoxelType type) {
  auto stored = [](VoxelType t) {
    switch (t) {
      case VoxelType::uint8: return StoredType::uint8;
      case VoxelType::int8: return StoredType::int8;
      case VoxelType::uint16: return StoredType::uint16;
      case VoxelType::int16: return StoredType::int16;
      case VoxelType::float32: break;
    }
    return StoredType::float32;
  };
  VolumeFileInfo info;
  info.format = FileFormat::raw;
  info.file = file;
  set_stored_type(info, file.string(), stored(type));
  set_dims(info, file.string(), {dims.x, dims.y, dims.z});
  info.data.file = file;
  info.data.stream_bytes = info.step_bytes();
  return info;
}

VolumeFileInfo read_volume_file_info(const std::filesystem::path& file, const VolumeFileRequest& request) {
  // A folder of DICOM files is one volume, its slices; any other folder is a series of time steps.
  if (is_dicom_folder(file)) {
    if (request.dims) throw InputError(file.string() + ": a DICOM series gives its own dims and type");
    VolumeFileInfo info = read_dicom_info(file);
    select_time_step(info, request.time_step);
    return info;
  }
  if (is_series(file)) return read_series_info(file, request);
  VolumeFileInfo info = read_single_info(file, request);
  select_time_step(info, request.time_step);
  return info;
}

Volume read_volume_file(const VolumeFileInfo& info, std::optional<glm::dvec2> range) {
  Volume volume;
  if (info.data.encoding == Encoding::netcdf) {
    VolumeFileInfo native = info;  // the NetCDF library hands out native byte order
    native.data.byte_order = std::endian::native == std::endian::big ? ByteOrder::big : ByteOrder::little;
    volume = decode_voxels(native, read_netcdf_step(info), stored_range(info, range));
  } else {
    volume = decode_voxels(info, read_step_bytes(info), stored_range(info, range));
  }
  volume.warnings = info.warnings;
  volume.file_info = std::make_shared<const VolumeFileInfo>(info);
  volume.file = info.file.string();
  return volume;
}

VolumeFileInfo volume_file_info(const VolumeSource& source) {
  VolumeFileRequest request{source.variable, source.time_step, std::nullopt, std::nullopt};
  if (source.dims.x > 0) request.dims = source.dims, request.type = source.type;
  VolumeFileInfo info = read_volume_file_info(source.file, request);
  if (source.right_handed) make_right_handed(info);
  return info;
}

void make_right_handed(VolumeFileInfo& info) {
  if (!info.patient || glm::determinant(info.patient->directions) >= 0.0) return;
  // Voxel k of the reversed axis is the file's dims - 1 - k, so the patient position of voxel 0 is the
  // old far end and the axis points back.
  PatientPose& pose = *info.patient;
  pose.origin += pose.directions[0] * (info.spacing.x * double(info.dims.x - 1));
  pose.directions[0] = -pose.directions[0];
  info.flipped.x = !info.flipped.x;
}

glm::dvec2 stored_range(const VolumeFileInfo& info, glm::dvec2 rescaled) {
  if (info.rescale.identity()) return rescaled;  // exactly the scene's numbers
  return (rescaled - info.rescale.intercept) / info.rescale.slope;  // slope > 0 keeps lo < hi
}

std::optional<glm::dvec2> stored_range(const VolumeFileInfo& info, std::optional<glm::dvec2> rescaled) {
  if (!rescaled) return std::nullopt;
  return stored_range(info, *rescaled);
}

glm::dvec2 rescaled_range(const VolumeFileInfo& info, glm::dvec2 stored) {
  if (info.rescale.identity()) return stored;
  return stored * info.rescale.slope + info.rescale.intercept;
}

void apply_scene_spacing(Volume& volume, const VolumeFileInfo& info, glm::dvec3 scene_spacing, bool spacing_from_scene) {
  if (!info.has_spacing) {
    volume.spacing = scene_spacing;
  } else if (spacing_from_scene && scene_spacing != info.spacing) {
    volume.spacing = scene_spacing;
    volume.warnings.push_back(info.file.string() + ": the scene's spacing " + spacing_text(scene_spacing) +
                              " overrides the file's " + spacing_text(info.spacing));
  }
}

Volume load_volume_file(const VolumeSource& source, glm::dvec3 scene_spacing, bool spacing_from_scene) {
  VolumeFileInfo info = volume_file_info(source);
  Volume volume = read_volume_file(info, source.range);
  apply_scene_spacing(volume, info, scene_spacing, spacing_from_scene);
  return volume;
}

}  // namespace strata
