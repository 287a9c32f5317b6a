#pragma once
// What the readers share: text headers (NRRD, MetaImage), strict number parsing, and the checks every
// header's dims, spacing and type go through, so that each format reports them the same way.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/number_text.hpp"
#include "strata/io/volume_file.hpp"

namespace strata {

// The text lines at the start of a file, up to and including the line for which `last` is true, or
// to the end of the file. `bytes` is where the data after that line begins.
struct TextHeader {
  std::vector<std::string> lines;  // without their "\n" or "\r\n"
  std::uint64_t bytes = 0;
  bool ended = false;              // a line ended it (not the end of the file)
};

// A header is text, and small: past max_header_bytes (1 MiB) without its end the file is not one.
inline constexpr std::size_t max_header_bytes = std::size_t(1) << 20;
TextHeader read_text_header(const std::filesystem::path& file, const std::string& name,
                            const std::function<bool(std::string_view)>& last);

std::string_view trim(std::string_view text);
std::string lowercase(std::string_view text);
std::vector<std::string_view> split_words(std::string_view text);
// Whole-token numbers (no trailing characters, no overflow), or nothing.
std::optional<std::int64_t> parse_integer(std::string_view text);
std::optional<double> parse_number(std::string_view text);

// dims from 1 to 4 sizes (x, y, z, time), each in [1, 65536], one step at most 16 GiB. Sets
// info.dims and info.time_steps; info.stored_type must be set. Throws InputError naming `name`.
void set_dims(VolumeFileInfo& info, const std::string& name, const std::vector<std::int64_t>& sizes);
// Each spacing finite and > 0. Sets info.spacing and info.has_spacing.
void set_spacing(VolumeFileInfo& info, const std::string& name, glm::dvec3 spacing);
// info.stored_type and the in-memory type it reads as; an unsupported type is an InputError.
void set_stored_type(VolumeFileInfo& info, const std::string& name, StoredType type);
// The header's rescale (Rescale), its fields named as the header names them ("scl_slope"): refused
// unless both are finite and the slope is > 0 (a falling slope would turn a scene's range around).
void set_rescale(VolumeFileInfo& info, const std::string& name, Rescale rescale, const std::string& slope_field,
                 const std::string& intercept_field);
// `what` names the header's own type word in the message: "type int32 is not supported ...".
[[noreturn]] void unsupported_type(const std::string& name, const std::string& what);

// Bytes before the data after skipping `lines` newlines of the (decompressed) stream at `data`. The
// lines must end within the stream's first max_header_bytes, or it is an InputError.
std::uint64_t offset_after_lines(const VolumeFileInfo& info, std::uint64_t lines);

// A detached data file named in a header, relative to the header's folder.
std::filesystem::path data_file_beside(const std::filesystem::path& header, std::string_view name);

}  // namespace strata
