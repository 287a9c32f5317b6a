#pragma once
// A raw file described by a small JSON sidecar next to it, `<file>.json` (so `ct.raw` has
// `ct.raw.json`): {"dims": [x, y, z], "type": "int16", "spacing": [..], "byte_order": "little",
// "offset": 0, "encoding": "raw", "time_steps": 1, "range": [lo, hi], "fill_value": v}. dims and type
// are required; unknown keys are errors, as in scene files.
#include <filesystem>

#include "strata/io/volume_file.hpp"

namespace strata {

std::filesystem::path sidecar_of(const std::filesystem::path& file);
VolumeFileInfo read_sidecar_info(const std::filesystem::path& file);

}  // namespace strata
