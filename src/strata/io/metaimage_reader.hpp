#pragma once
// MetaImage (ITK's MetaIO): "Key = Value" text lines ending with ElementDataFile, then the data (.mha,
// "ElementDataFile = LOCAL") or a detached data file (.mhd). Binary data only, either byte order
// (BinaryDataByteOrderMSB), uncompressed or zlib-compressed (CompressedData = True), one channel,
// 2 to 4 dimensions (a 4th is time steps). HeaderSize skips bytes of a detached file (-1: the data ends
// it). ElementMin and ElementMax, when given, are the declared value range.
#include <filesystem>

#include "strata/io/volume_file.hpp"

namespace strata {

VolumeFileInfo read_metaimage_info(const std::filesystem::path& file);

}  // namespace strata
