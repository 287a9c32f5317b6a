#include "strata/io/nrrd_reader.hpp"

#include <array>
#include <cmath>
#include <map>
#include <set>

#include "strata/io/input_file.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

// Field names without spaces ("space directions" and "spacedirections" are the same field).
const std::set<std::string> used_fields = {"dimension", "type", "sizes", "endian", "encoding", "spacings",
                                           "spacedirections", "datafile", "lineskip", "byteskip"};
// Fields that describe the data without changing its layout: accepted and not used.
const std::set<std::string> ignored_fields = {
    "content", "kinds", "centers", "centerings", "labels", "units", "axismins", "axismaxs", "thicknesses",
    "spaceunits", "spaceorigin", "measurementframe", "min", "max", "oldmin", "oldmax", "sampleunits",
    "number", "blocksize", "space", "spacedimension"};

using Fields = std::map<std::string, std::string>;

std::string field_key(std::string_view name) {
  std::string key;
  for (char c : lowercase(name))
    if (c != ' ') key += c;
  return key;
}

Fields parse_fields(const std::string& name, const TextHeader& header, std::vector<std::string>& warnings) {
  Fields fields;
  for (std::size_t i = 1; i < header.lines.size(); ++i) {
    std::string_view line = header.lines[i];
    if (line.empty() || line.front() == '#') continue;
    if (line.find(":=") != std::string_view::npos) continue;  // key/value pairs: comments for Strata
    std::size_t colon = line.find(": ");
    if (colon == std::string_view::npos)
      throw InputError(name + ": header line " + std::to_string(i + 1) + " is not \"field: value\"");
    std::string key = field_key(line.substr(0, colon));
    if (!used_fields.count(key) && !ignored_fields.count(key))
      warnings.push_back(name + ": ignoring unknown NRRD field \"" + std::string(line.substr(0, colon)) + "\"");
    if (!fields.emplace(key, std::string(trim(line.substr(colon + 2)))).second)
      throw InputError(name + ": field \"" + std::string(line.substr(0, colon)) + "\" appears twice");
  }
  return fields;
}

const std::string& required(const Fields& fields, const std::string& name, const std::string& key) {
  auto it = fields.find(key);
  if (it == fields.end()) throw InputError(name + ": the header has no \"" + key + "\" field");
  return it->second;
}

StoredType parse_type(const std::string& name, const std::string& text) {
  static const std::map<std::string, StoredType> types = {
      {"signed char", StoredType::int8}, {"int8", StoredType::int8}, {"int8_t", StoredType::int8},
      {"uchar", StoredType::uint8}, {"unsigned char", StoredType::uint8}, {"uint8", StoredType::uint8},
      {"uint8_t", StoredType::uint8}, {"short", StoredType::int16}, {"short int", StoredType::int16},
      {"signed short", StoredType::int16}, {"signed short int", StoredType::int16}, {"int16", StoredType::int16},
      {"int16_t", StoredType::int16}, {"ushort", StoredType::uint16}, {"unsigned short", StoredType::uint16},
      {"unsigned short int", StoredType::uint16}, {"uint16", StoredType::uint16}, {"uint16_t", StoredType::uint16},
      {"int", StoredType::int32}, {"signed int", StoredType::int32}, {"int32", StoredType::int32},
      {"int32_t", StoredType::int32}, {"uint", StoredType::uint32}, {"unsigned int", StoredType::uint32},
      {"uint32", StoredType::uint32}, {"uint32_t", StoredType::uint32}, {"longlong", StoredType::int64},
      {"long long", StoredType::int64}, {"long long int", StoredType::int64}, {"signed long long", StoredType::int64},
      {"signed long long int", StoredType::int64}, {"int64", StoredType::int64}, {"int64_t", StoredType::int64},
      {"ulonglong", StoredType::uint64}, {"unsigned long long", StoredType::uint64},
      {"unsigned long long int", StoredType::uint64}, {"uint64", StoredType::uint64}, {"uint64_t", StoredType::uint64},
      {"float", StoredType::float32}, {"double", StoredType::float64}};
  auto it = types.find(lowercase(text));
  if (it == types.end()) unsupported_type(name, "\"" + text + "\"");
  return it->second;
}

std::vector<std::int64_t> parse_sizes(const std::string& name, const std::string& text, std::int64_t dimension) {
  std::vector<std::int64_t> sizes;
  for (std::string_view word : split_words(text)) {
    std::optional<std::int64_t> size = parse_integer(word);
    if (!size) throw InputError(name + ": sizes: \"" + std::string(word) + "\" is not an integer");
    sizes.push_back(*size);
  }
  if (std::int64_t(sizes.size()) != dimension)
    throw InputError(name + ": sizes has " + std::to_string(sizes.size()) + " values for dimension " +
                     std::to_string(dimension));
  return sizes;
}

// "(1,0,0) (0,1.5,0) none": one vector or "none" per axis.
std::vector<std::optional<double>> direction_lengths(const std::string& name, const std::string& text) {
  std::vector<std::optional<double>> lengths;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ' ' || text[i] == '\t') { ++i; continue; }
    if (text.compare(i, 4, "none") == 0) { lengths.push_back(std::nullopt); i += 4; continue; }
    std::size_t close = text.find(')', i);
    if (text[i] != '(' || close == std::string::npos)
      throw InputError(name + ": space directions: expected \"(x,y,z)\" or \"none\" per axis, got \"" + text + "\"");
    double sum = 0.0;
    std::string inner = text.substr(i + 1, close - i - 1);
    std::size_t start = 0;
    while (start <= inner.size()) {
      std::size_t comma = std::min(inner.find(',', start), inner.size());
      std::optional<double> c = parse_number(std::string_view(inner).substr(start, comma - start));
      if (!c || !std::isfinite(*c)) throw InputError(name + ": space directions: \"(" + inner + ")\" is not a vector of numbers");
      sum += *c * *c;
      start = comma + 1;
    }
    lengths.push_back(std::sqrt(sum));
    i = close + 1;
  }
  return lengths;
}

std::vector<std::optional<double>> spacing_values(const std::string& name, const std::string& text) {
  std::vector<std::optional<double>> values;
  for (std::string_view word : split_words(text)) {
    std::optional<double> v = parse_number(word);
    if (!v) throw InputError(name + ": spacings: \"" + std::string(word) + "\" is not a number");
    values.push_back(std::isnan(*v) ? std::nullopt : v);  // nan: a non-spatial axis
  }
  return values;
}

// Spacing of the spatial axes (the first three, or two for an image): from "space directions" if
// given, else "spacings"; with neither, the header gives none.
void set_nrrd_spacing(VolumeFileInfo& info, const std::string& name, const Fields& fields, std::int64_t dimension) {
  bool directions = fields.count("spacedirections") > 0;
  if (!directions && !fields.count("spacings")) return;
  const std::string key = directions ? "space directions" : "spacings";
  auto values = directions ? direction_lengths(name, fields.at("spacedirections")) : spacing_values(name, fields.at("spacings"));
  if (std::int64_t(values.size()) != dimension)
    throw InputError(name + ": " + key + " has " + std::to_string(values.size()) + " entries for dimension " +
                     std::to_string(dimension));
  glm::dvec3 spacing(1.0);
  for (std::int64_t axis = 0; axis < std::min<std::int64_t>(dimension, 3); ++axis) {
    if (!values[std::size_t(axis)]) throw InputError(name + ": " + key + ": spatial axis " + std::to_string(axis) + " has none");
    spacing[int(axis)] = *values[std::size_t(axis)];
  }
  set_spacing(info, name, spacing);
}

Encoding parse_encoding(const std::string& name, const std::string& text) {
  std::string e = lowercase(text);
  if (e == "raw") return Encoding::raw;
  if (e == "gzip" || e == "gz") return Encoding::gzip;
  throw InputError(name + ": encoding \"" + text + "\" is not supported; Strata reads raw and gzip NRRD data");
}

ByteOrder parse_endian(const std::string& name, const Fields& fields, StoredType type) {
  auto it = fields.find("endian");
  if (it == fields.end()) {
    if (stored_size(type) == 1) return ByteOrder::little;
    throw InputError(name + ": the header has no \"endian\" field, which " + to_string(type) + " data needs");
  }
  if (lowercase(it->second) == "little") return ByteOrder::little;
  if (lowercase(it->second) == "big") return ByteOrder::big;
  throw InputError(name + ": endian \"" + it->second + "\" is neither little nor big");
}

std::int64_t skip_field(const std::string& name, const Fields& fields, const std::string& key, std::int64_t lowest) {
  auto it = fields.find(key);
  if (it == fields.end()) return 0;
  std::optional<std::int64_t> value = parse_integer(it->second);
  if (!value || *value < lowest)
    throw InputError(name + ": " + key + " \"" + it->second + "\" must be an integer >= " + std::to_string(lowest));
  return *value;
}

void set_data_file(VolumeFileInfo& info, const std::string& name, const Fields& fields, const TextHeader& header) {
  auto it = fields.find("datafile");
  if (it == fields.end()) {
    if (!header.ended) throw InputError(name + ": no blank line ends the header, and it names no data file");
    info.data.file = info.file;
    info.data.stream_start = header.bytes;
    return;
  }
  std::vector<std::string_view> words = split_words(it->second);
  if (words.size() != 1 || words[0] == "LIST" || it->second.find('%') != std::string::npos)
    throw InputError(name + ": data file \"" + it->second + "\": lists and patterns of data files are not supported");
  info.data.file = data_file_beside(info.file, words[0]);
}

// Byte skip -1 puts the data at the end of the file; otherwise the data must end the (decompressed)
// stream exactly, so a header whose sizes disagree with its data is caught.
void set_data_offset(VolumeFileInfo& info, const std::string& name, const Fields& fields) {
  std::int64_t lines = skip_field(name, fields, "lineskip", 0);
  std::int64_t bytes = skip_field(name, fields, "byteskip", -1);
  std::uint64_t total = std::uint64_t(info.time_steps) * info.time_step_bytes;
  if (lines > 0) info.data.offset = offset_after_lines(info, std::uint64_t(lines));
  if (bytes >= 0) {
    info.data.offset += std::uint64_t(bytes);
    info.data.stream_bytes = info.data.offset + total;
    return;
  }
  if (info.data.encoding != Encoding::raw) throw InputError(name + ": byte skip -1 needs raw encoding");
  std::uint64_t size = input_file_size(info.data.file, data_file_phrase(info), "volume file");
  if (size < info.data.stream_start + total)
    throw InputError(data_file_phrase(info) + ": size " + std::to_string(size) + " bytes, less than the " +
                     std::to_string(total) + " bytes of data the header describes");
  info.data.offset = size - info.data.stream_start - total;
}

void check_magic(const std::string& name, const TextHeader& header) {
  const std::string& first = header.lines.empty() ? std::string() : header.lines[0];
  bool ok = first.size() == 8 && first.compare(0, 7, "NRRD000") == 0 && first[7] >= '1' && first[7] <= '9';
  if (!ok) throw InputError(name + ": not a NRRD file (the first line is not NRRD0001 to NRRD0009)");
}

}  // namespace

VolumeFileInfo read_nrrd_info(const std::filesystem::path& file) {
  const std::string name = file.string();
  TextHeader header = read_text_header(file, name, [](std::string_view line) { return line.empty(); });
  check_magic(name, header);
  VolumeFileInfo info;
  info.format = FileFormat::nrrd;
  info.file = file;
  Fields fields = parse_fields(name, header, info.warnings);
  std::optional<std::int64_t> dimension = parse_integer(required(fields, name, "dimension"));
  if (!dimension || *dimension < 1 || *dimension > 4)
    throw InputError(name + ": dimension \"" + fields.at("dimension") + "\": Strata reads 1 to 4 axes");
  set_stored_type(info, name, parse_type(name, required(fields, name, "type")));
  set_dims(info, name, parse_sizes(name, required(fields, name, "sizes"), *dimension));
  set_nrrd_spacing(info, name, fields, *dimension);
  info.data.encoding = parse_encoding(name, required(fields, name, "encoding"));
  info.data.byte_order = parse_endian(name, fields, info.stored_type);
  set_data_file(info, name, fields, header);
  set_data_offset(info, name, fields);
  return info;
}

}  // namespace strata
