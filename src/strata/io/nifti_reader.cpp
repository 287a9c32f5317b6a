#include "strata/io/nifti_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>

#include <nifti2_io.h>

#include "strata/io/input_file.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

struct NiftiImageFree {
  void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using NiftiImage = std::unique_ptr<nifti_image, NiftiImageFree>;

constexpr std::size_t nifti1_header_bytes = 348;
constexpr int nifti_msb_first = 2;  // niftilib's MSB_FIRST, which nifti2_io.h keeps to the library's own sources
constexpr std::size_t nifti2_header_bytes = 540;

bool is_gzip_name(const std::filesystem::path& file) { return lowercase(file.extension().string()) == ".gz"; }

// The first bytes of the file, decompressed if it is gzip, for the signature check.
std::vector<std::byte> header_bytes(const std::filesystem::path& file, const std::string& name) {
  std::vector<std::byte> bytes(nifti2_header_bytes);
  std::size_t got = 0;
  if (is_gzip_name(file)) {
    InflateReader reader(file, 0, Encoding::gzip, name);
    got = reader.read(bytes.data(), bytes.size());
  } else {
    std::ifstream in = open_input_file(file, name, "volume file");
    in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
    got = std::size_t(in.gcount());
  }
  bytes.resize(got);
  return bytes;
}

template <class T>
T value_at(const std::vector<std::byte>& bytes, std::size_t offset, bool swap) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, bytes.data() + offset, sizeof(T));
  if (swap) std::reverse(raw, raw + sizeof(T));
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

// The header's own dims and pixdim, checked before the library sees them: niftilib quietly turns a
// pixdim of 0 into 1, and refuses bad dims without saying why.
void check_dims_and_pixdim(const std::vector<std::byte>& bytes, bool nifti2, bool swap, const std::string& name) {
  auto dim = [&](int i) {
    return nifti2 ? value_at<std::int64_t>(bytes, 16 + 8 * std::size_t(i), swap)
                  : std::int64_t(value_at<std::int16_t>(bytes, 40 + 2 * std::size_t(i), swap));
  };
  auto pixdim = [&](int i) {
    return nifti2 ? value_at<double>(bytes, 104 + 8 * std::size_t(i), swap)
                  : double(value_at<float>(bytes, 76 + 4 * std::size_t(i), swap));
  };
  std::int64_t ndim = dim(0);
  if (ndim < 1 || ndim > 7) throw InputError(name + ": dim[0] is " + std::to_string(ndim) + ", expected 1 to 7 dimensions");
  std::string dims, spacings;
  bool bad_dims = false, bad_spacing = false;
  for (int i = 1; i <= int(ndim); ++i) {
    dims.append(i > 1 ? " " : "").append(std::to_string(dim(i)));
    bad_dims = bad_dims || dim(i) < 1;
    if (i > 3) continue;
    spacings.append(i > 1 ? " " : "").append(number_text(pixdim(i)));
    bad_spacing = bad_spacing || !std::isfinite(pixdim(i)) || !(pixdim(i) > 0.0);
  }
  if (bad_dims) throw InputError(name + ": sizes " + dims + " must each be in [1, 65536]");
  if (bad_spacing) throw InputError(name + ": spacing (pixdim) " + spacings + ": each must be a finite number > 0");
}

// sizeof_hdr (348 or 540, in either byte order) and the magic string, so that a file that is not
// NIfTI at all says so instead of getting the library's silent refusal.
void check_header(const std::filesystem::path& file, const std::string& name) {
  std::vector<std::byte> bytes = header_bytes(file, name);
  if (bytes.size() < 4) throw InputError(name + ": truncated: " + std::to_string(bytes.size()) + " bytes, no NIfTI header");
  std::int32_t native = value_at<std::int32_t>(bytes, 0, false), size = native;
  bool swap = size != 348 && size != 540;
  if (swap) size = value_at<std::int32_t>(bytes, 0, true);
  if (size != 348 && size != 540)
    throw InputError(name + ": not a NIfTI file (sizeof_hdr is " + std::to_string(native) + ", expected 348 or 540)");
  bool nifti2 = size == 540;
  std::size_t need = nifti2 ? nifti2_header_bytes : nifti1_header_bytes;
  if (bytes.size() < need)
    throw InputError(name + ": truncated: " + std::to_string(bytes.size()) + " bytes, but the NIfTI header needs " +
                     std::to_string(need));
  const char* magic = reinterpret_cast<const char*>(bytes.data()) + (nifti2 ? 4 : 344);
  bool ok = nifti2 ? (std::memcmp(magic, "n+2", 4) == 0 || std::memcmp(magic, "ni2", 4) == 0)
                   : (std::memcmp(magic, "n+1", 4) == 0 || std::memcmp(magic, "ni1", 4) == 0);
  if (!ok) throw InputError(name + ": not a NIfTI file (no n+1 or n+2 magic)");
  check_dims_and_pixdim(bytes, nifti2, swap, name);
}

NiftiImage read_header(const std::filesystem::path& file, const std::string& name) {
  // The library reports problems on stderr unless its debug level is 0, and engine/ prints nothing.
  static std::once_flag quiet;
  std::call_once(quiet, [] { nifti_set_debug_level(0); });
  NiftiImage image(nifti_image_read(file.c_str(), 0));
  if (!image) throw InputError(name + ": the NIfTI library rejects the header (its dims, datatype or vox_offset)");
  return image;
}

StoredType stored_type(const std::string& name, const nifti_image& image) {
  switch (image.datatype) {
    case DT_UINT8: return StoredType::uint8;
    case DT_INT8: return StoredType::int8;
    case DT_UINT16: return StoredType::uint16;
    case DT_INT16: return StoredType::int16;
    case DT_UINT32: return StoredType::uint32;
    case DT_INT32: return StoredType::int32;
    case DT_UINT64: return StoredType::uint64;
    case DT_INT64: return StoredType::int64;
    case DT_FLOAT32: return StoredType::float32;
    case DT_FLOAT64: return StoredType::float64;
    default: break;
  }
  unsupported_type(name, std::string(nifti_datatype_string(image.datatype)));
}

std::vector<std::int64_t> sizes(const std::string& name, const nifti_image& image) {
  for (int axis = 5; axis <= 7; ++axis)
    if (image.dim[axis] > 1)
      throw InputError(name + ": dim[" + std::to_string(axis) + "] is " + std::to_string(image.dim[axis]) +
                       "; Strata reads up to 4 dimensions (x, y, z, time)");
  std::int64_t ndim = std::clamp<std::int64_t>(image.dim[0], 1, 4);
  return std::vector<std::int64_t>(image.dim + 1, image.dim + 1 + ndim);
}

void set_values(VolumeFileInfo& info, const std::string& name, const nifti_image& image) {
  if (std::isfinite(image.cal_min) && std::isfinite(image.cal_max) && image.cal_max > image.cal_min)
    info.value_range = glm::dvec2(image.cal_min, image.cal_max);
  // A slope of 0 means no scaling (the standard's rule); the library turns a non-finite one into 0.
  if (image.scl_slope == 0.0) return;
  set_rescale(info, name, {double(image.scl_slope), double(image.scl_inter)}, "scl_slope", "scl_inter");
}

// NIfTI's pose is the sform where its code says it is set, else the qform (the library builds both
// matrices, the qform's with qfac), in RAS; PatientPose is DICOM's LPS, so x and y change sign.
void set_pose(VolumeFileInfo& info, const nifti_image& image) {
  const nifti_dmat44* m = image.sform_code > 0 ? &image.sto_xyz : image.qform_code > 0 ? &image.qto_xyz : nullptr;
  if (m == nullptr) return;
  PatientPose pose;
  for (int r = 0; r < 3; ++r) {
    const double flip = r < 2 ? -1.0 : 1.0;
    pose.origin[r] = flip * m->m[r][3];
    for (int c = 0; c < 3; ++c) pose.directions[c][r] = flip * m->m[r][c] / info.spacing[c];
  }
  info.patient = pose;
}

void set_location(VolumeFileInfo& info, const std::string& name, const nifti_image& image) {
  if (image.nifti_type != NIFTI_FTYPE_NIFTI1_1 && image.nifti_type != NIFTI_FTYPE_NIFTI2_1)
    throw InputError(name + ": a NIfTI header with a separate .img file is not supported; use a .nii file");
  info.data.file = image.iname ? std::filesystem::path(image.iname) : info.file;
  info.data.encoding = is_gzip_name(info.data.file) ? Encoding::gzip : Encoding::raw;
  info.data.byte_order = image.byteorder == nifti_msb_first ? ByteOrder::big : ByteOrder::little;
  if (image.iname_offset < 0) throw InputError(name + ": vox_offset " + std::to_string(image.iname_offset) + " is negative");
  info.data.offset = std::uint64_t(image.iname_offset);
  info.data.stream_bytes = info.data.offset + std::uint64_t(info.time_steps) * info.time_step_bytes;
}

}  // namespace

VolumeFileInfo read_nifti_info(const std::filesystem::path& file) {
  const std::string name = file.string();
  check_header(file, name);
  NiftiImage image = read_header(file, name);
  VolumeFileInfo info;
  info.format = FileFormat::nifti;
  info.file = file;
  set_stored_type(info, name, stored_type(name, *image));
  set_dims(info, name, sizes(name, *image));
  glm::dvec3 spacing(image->dx, image->dy, image->dz);
  for (int axis = int(std::max<std::int64_t>(image->dim[0], 1)); axis < 3; ++axis) spacing[axis] = 1.0;  // a 2D image
  set_spacing(info, name, spacing);
  set_values(info, name, *image);
  set_pose(info, *image);
  set_location(info, name, *image);
  return info;
}

}  // namespace strata
