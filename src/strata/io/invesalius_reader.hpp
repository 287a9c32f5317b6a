#pragma once
// InVesalius 3 projects (.inv3): a gzip-compressed tar whose main.plist (an XML property list) gives the
// volume's dtype, shape (z, y, x), spacing (x, y, z) and scalar range, and whose member it names
// (matrix.dat) holds the voxels, uncompressed, x fastest, in the byte order of the machine that wrote
// it: little-endian unless the dtype says otherwise ("<i2", ">i2"). The data's offset counts bytes of
// the decompressed tar.
#include <filesystem>

#include <nlohmann/json_fwd.hpp>

#include "strata/io/volume_file.hpp"

namespace strata {

VolumeFileInfo read_invesalius_info(const std::filesystem::path& file);

// An XML property list as JSON (dict -> object, array, string, integer, real, true/false; data and date
// as strings). Throws InputError "<name>: ..." for malformed or unsupported XML.
nlohmann::json parse_plist(std::string_view text, const std::string& name);

}  // namespace strata
