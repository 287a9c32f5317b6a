#include "strata/io/reader_support.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>

#include "strata/io/input_file.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

std::string read_prefix(const std::filesystem::path& file, const std::string& name, std::size_t limit) {
  std::uint64_t size = input_file_size(file, name, "volume file");
  std::ifstream in = open_input_file(file, name, "volume file");
  std::string text(std::size_t(std::min<std::uint64_t>(size, limit)), '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  return text;
}

std::string sizes_text(const std::vector<std::int64_t>& sizes) {
  std::string text;
  for (std::int64_t s : sizes) text.append(text.empty() ? "" : " ").append(std::to_string(s));
  return text;
}

}  // namespace

TextHeader read_text_header(const std::filesystem::path& file, const std::string& name,
                            const std::function<bool(std::string_view)>& last) {
  // One byte past the limit tells "a header of exactly 1 MiB" from "a longer file".
  std::string text = read_prefix(file, name, max_header_bytes + 1);
  TextHeader header;
  std::size_t begin = 0;
  while (begin < text.size() && begin < max_header_bytes) {
    std::size_t end = text.find('\n', begin);
    bool has_newline = end != std::string::npos;
    std::string_view line(text.data() + begin, (has_newline ? end : text.size()) - begin);
    if (line.find('\0') != std::string_view::npos)
      throw InputError(name + ": the header is not text (a NUL byte in line " + std::to_string(header.lines.size() + 1) + ")");
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    header.lines.emplace_back(line);
    begin = has_newline ? end + 1 : text.size();
    header.bytes = begin;
    if (has_newline && last(line)) {
      header.ended = true;
      return header;
    }
  }
  if (text.size() > max_header_bytes)
    throw InputError(name + ": no end of the header in its first " + std::to_string(max_header_bytes) + " bytes");
  return header;
}

std::string_view trim(std::string_view text) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && space(text.front())) text.remove_prefix(1);
  while (!text.empty() && space(text.back())) text.remove_suffix(1);
  return text;
}

std::string lowercase(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  return words;
}

std::optional<std::int64_t> parse_integer(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::int64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<double> parse_number(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

void set_dims(VolumeFileInfo& info, const std::string& name, const std::vector<std::int64_t>& sizes) {
  if (sizes.empty() || sizes.size() > 4) throw InputError(name + ": " + std::to_string(sizes.size()) + " axes, expected 1 to 4");
  for (std::int64_t s : sizes)
    if (s < 1 || s > 65536) throw InputError(name + ": sizes " + sizes_text(sizes) + " must each be in [1, 65536]");
  glm::ivec3 dims(1);
  for (std::size_t i = 0; i < std::min<std::size_t>(3, sizes.size()); ++i) dims[int(i)] = int(sizes[i]);
  if (std::string problem = dims_problem(dims, info.type); !problem.empty()) throw InputError(name + ": " + problem);
  info.dims = dims;
  info.time_steps = sizes.size() == 4 ? int(sizes[3]) : 1;
  info.time_step_bytes = info.step_bytes();
}

void set_spacing(VolumeFileInfo& info, const std::string& name, glm::dvec3 spacing) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(spacing[i]) || !(spacing[i] > 0.0)) {
      std::string text;
      for (int j = 0; j < 3; ++j) text.append(j ? " " : "").append(number_text(spacing[j]));
      throw InputError(name + ": spacing " + text + ": each must be a finite number > 0");
    }
  }
  info.spacing = spacing;
  info.has_spacing = true;
}

void unsupported_type(const std::string& name, const std::string& what) {
  throw InputError(name + ": voxel type " + what +
                   " is not supported; Strata reads uint8, int8, uint16, int16, float32, and int32, uint32 and float64 "
                   "(as float32)");
}

void set_rescale(VolumeFileInfo& info, const std::string& name, Rescale rescale, const std::string& slope_field,
                 const std::string& intercept_field) {
  if (!std::isfinite(rescale.slope) || !(rescale.slope > 0.0) || !std::isfinite(rescale.intercept))
    throw InputError(name + ": " + slope_field + " " + number_text(rescale.slope) + " and " + intercept_field + " " +
                     number_text(rescale.intercept) + ": Strata needs a finite slope > 0 and a finite intercept");
  info.rescale = rescale;
}

void set_stored_type(VolumeFileInfo& info, const std::string& name, StoredType type) {
  std::optional<VoxelType> in_memory = voxel_type_for(type);
  if (!in_memory) unsupported_type(name, to_string(type));
  info.stored_type = type;
  info.type = *in_memory;
}

std::uint64_t offset_after_lines(const VolumeFileInfo& info, std::uint64_t lines) {
  const DataLocation& d = info.data;
  const std::string name = data_file_phrase(info);
  std::uint64_t seen = 0, offset = 0;
  auto count = [&](const std::byte* bytes, std::size_t n) {
    for (std::size_t i = 0; i < n && seen < lines; ++i, ++offset)
      if (bytes[i] == std::byte('\n')) ++seen;
  };
  // Skipped lines are text before the data (a header of its own): they are looked for in the first
  // max_header_bytes only, so that a line skip over a gzip bomb without line ends inflates no more.
  std::vector<std::byte> buffer(1 << 16);
  std::uint64_t scanned = 0;
  auto scan = [&](auto&& read) {
    while (seen < lines && scanned < max_header_bytes) {
      std::size_t got = read(buffer.data(), std::size_t(std::min<std::uint64_t>(buffer.size(), max_header_bytes - scanned)));
      if (got == 0) break;
      count(buffer.data(), got);
      scanned += got;
    }
  };
  if (d.encoding == Encoding::raw) {
    std::ifstream in = open_input_file(d.file, name, "volume file");
    in.seekg(std::streamoff(d.stream_start));
    scan([&](std::byte* out, std::size_t n) {
      in.read(reinterpret_cast<char*>(out), std::streamsize(n));
      return std::size_t(std::max<std::streamsize>(in.gcount(), 0));
    });
  } else {
    InflateReader reader(d.file, d.stream_start, d.encoding, name);
    scan([&](std::byte* out, std::size_t n) { return reader.read(out, n); });
  }
  if (seen < lines && scanned >= max_header_bytes)
    throw InputError(name + ": line skip " + std::to_string(lines) + ": fewer line ends in the first " +
                     std::to_string(max_header_bytes) + " bytes of the data");
  if (seen < lines) throw InputError(name + ": line skip " + std::to_string(lines) + " goes past the end of the data");
  return offset;
}

std::filesystem::path data_file_beside(const std::filesystem::path& header, std::string_view name) {
  std::filesystem::path path{std::string(name)};
  if (path.is_relative()) path = header.parent_path() / path;
  return path.lexically_normal();
}

}  // namespace strata
