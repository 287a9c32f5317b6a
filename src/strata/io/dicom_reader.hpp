#pragma once
// DICOM through GDCM (Debian's libgdcm-dev; docs/formats.md says why GDCM): a folder holding one
// series of single-frame slices, or one multi-frame (enhanced) file. GDCM parses the files and
// decodes every transfer syntax it knows (uncompressed, RLE, JPEG, JPEG-LS, JPEG 2000); Strata checks
// the series itself, so that each refusal says what is wrong:
// - the slices are sorted by their position along the slice normal (ImagePositionPatient projected
//   on the cross product of ImageOrientationPatient's row and column), never by file name or
//   instance number, and the z spacing is the step between those positions;
// - a folder with several series is refused, listing them; so are uneven or missing slices, two
//   slices at one position, slices of differing size, type, orientation, pixel spacing or rescale,
//   and slices offset within their planes (a gantry tilt), which would need resampling;
// - a series of one slice is not a volume.
// Rescale slope and intercept become the volume's Rescale (Hounsfield units for CT: units "HU"); the
// orientation and position are recorded (VolumeFileInfo::patient) for what needs patient coordinates.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "strata/io/volume_file.hpp"

namespace strata {

// A DICOM Part 10 file: "DICM" after the 128-byte preamble.
bool is_dicom_file(const std::filesystem::path& file);
// A folder whose regular files include a DICOM file.
bool is_dicom_folder(const std::filesystem::path& folder);

// The description of the series in `path` (a folder) or of the multi-frame file `path`. Throws
// InputError naming the folder or file and the problem.
VolumeFileInfo read_dicom_info(const std::filesystem::path& path);

// The voxels of info's slices (info.data.slices, in z order) in the stored type, native byte order,
// x fastest. Throws InputError naming a file that GDCM cannot decode or whose size changed.
std::vector<std::byte> read_dicom_voxels(const VolumeFileInfo& info);

}  // namespace strata
