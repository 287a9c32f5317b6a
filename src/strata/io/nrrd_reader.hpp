#pragma once
// NRRD (teem's "nearly raw raster data"): a text header then the data (.nrrd), or a header alone
// naming a detached data file (.nhdr). Raw and gzip encodings, either byte order, "spacings" or
// "space directions" (the length of each axis's direction is its spacing), "byte skip" (-1: the data
// ends the file) and "line skip". 2 to 4 axes: the first three are x, y, z; a 4th is time steps.
#include <filesystem>

#include "strata/io/volume_file.hpp"

namespace strata {

VolumeFileInfo read_nrrd_info(const std::filesystem::path& file);

}  // namespace strata
