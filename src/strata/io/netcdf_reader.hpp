#pragma once
// NetCDF (classic, 64-bit offset, CDF-5 and netCDF-4/HDF5 files) through the NetCDF C library: one
// variable chosen by name (or the only gridded one), its last three dimensions x, y, z (x fastest) and a
// leading time dimension (the first of four, or the unlimited one) as time steps. For classic files the
// data's byte offset and record stride are recorded too (raw, big-endian). Spacing comes from the coordinate variables (unevenly spaced ones give
// their mean step, with a warning); an axis whose coordinates decrease, or a vertical axis with
// positive = "down", is flipped so that x, y, z point east, north and up. _FillValue (or missing_value)
// is the fill value; valid_range (or valid_min and valid_max, or actual_range) the declared range.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "strata/io/volume_file.hpp"

namespace strata {

VolumeFileInfo read_netcdf_info(const std::filesystem::path& file, const std::string& variable);

// The chosen time step's voxels in file order (not yet flipped), in native byte order: the library
// converts them (info.data.byte_order describes the file, big-endian for classic files).
std::vector<std::byte> read_netcdf_step(const VolumeFileInfo& info);

}  // namespace strata
