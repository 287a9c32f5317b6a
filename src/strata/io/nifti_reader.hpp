#pragma once
// NIfTI-1 and NIfTI-2 single files (.nii, and .nii.gz compressed with gzip), read through the NIfTI
// library (niftilib's nifti2_io, which reads both versions and either byte order). dims 1 to 4 (a 4th is
// time steps), pixdim as spacing, cal_min/cal_max (when cal_max > cal_min) as the declared value
// range. Orientation (qform, sform) is not applied: voxel axes are world axes. scl_slope and scl_inter
// are not applied either: the transfer function sees stored values (a warning says so).
#include <filesystem>

#include "strata/io/volume_file.hpp"

namespace strata {

VolumeFileInfo read_nifti_info(const std::filesystem::path& file);

}  // namespace strata
