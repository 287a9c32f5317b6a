#include "strata/io/metaimage_reader.hpp"

#include <cmath>
#include <map>

#include "strata/io/input_file.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/core/errors.hpp"

namespace strata {

namespace {

using Fields = std::map<std::string, std::string>;  // lowercase key -> value

bool is_data_file_line(std::string_view line) {
  std::size_t equals = line.find('=');
  return equals != std::string_view::npos && lowercase(trim(line.substr(0, equals))) == "elementdatafile";
}

Fields parse_fields(const std::string& name, const TextHeader& header) {
  if (!header.ended) throw InputError(name + ": not a MetaImage header (no ElementDataFile line)");
  Fields fields;
  for (std::size_t i = 0; i < header.lines.size(); ++i) {
    std::string_view line = trim(header.lines[i]);
    if (line.empty()) continue;
    std::size_t equals = line.find('=');
    if (equals == std::string_view::npos)
      throw InputError(name + ": header line " + std::to_string(i + 1) + " is not \"Key = Value\"");
    std::string key = lowercase(trim(line.substr(0, equals)));
    if (!fields.emplace(key, std::string(trim(line.substr(equals + 1)))).second)
      throw InputError(name + ": key \"" + std::string(trim(line.substr(0, equals))) + "\" appears twice");
  }
  return fields;
}

const std::string* find(const Fields& fields, const std::string& key) {
  auto it = fields.find(key);
  return it == fields.end() ? nullptr : &it->second;
}

const std::string& required(const Fields& fields, const std::string& name, const std::string& key, const char* shown) {
  const std::string* value = find(fields, key);
  if (!value) throw InputError(name + ": the header has no " + shown);
  return *value;
}

// True/False; absent is `fallback`.
bool flag(const Fields& fields, const std::string& name, const std::string& key, bool fallback) {
  const std::string* value = find(fields, key);
  if (!value) return fallback;
  std::string v = lowercase(*value);
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  throw InputError(name + ": " + key + " \"" + *value + "\" is neither True nor False");
}

StoredType parse_type(const std::string& name, const std::string& text) {
  static const std::map<std::string, StoredType> types = {
      {"MET_UCHAR", StoredType::uint8},   {"MET_CHAR", StoredType::int8},          {"MET_USHORT", StoredType::uint16},
      {"MET_SHORT", StoredType::int16},   {"MET_UINT", StoredType::uint32},        {"MET_INT", StoredType::int32},
      {"MET_ULONG", StoredType::uint32},  {"MET_LONG", StoredType::int32},         {"MET_ULONG_LONG", StoredType::uint64},
      {"MET_LONG_LONG", StoredType::int64}, {"MET_FLOAT", StoredType::float32},   {"MET_DOUBLE", StoredType::float64}};
  auto it = types.find(text);
  if (it == types.end()) unsupported_type(name, "\"" + text + "\"");
  return it->second;
}

std::vector<double> numbers(const std::string& name, const std::string& key, const std::string& text, std::size_t count) {
  std::vector<double> values;
  for (std::string_view word : split_words(text)) {
    std::optional<double> v = parse_number(word);
    if (!v) throw InputError(name + ": " + key + ": \"" + std::string(word) + "\" is not a number");
    values.push_back(*v);
  }
  if (values.size() != count)
    throw InputError(name + ": " + key + " has " + std::to_string(values.size()) + " values for NDims " + std::to_string(count));
  return values;
}

std::vector<std::int64_t> parse_sizes(const std::string& name, const std::string& text, std::size_t ndims) {
  std::vector<std::int64_t> sizes;
  for (std::string_view word : split_words(text)) {
    std::optional<std::int64_t> size = parse_integer(word);
    if (!size) throw InputError(name + ": DimSize: \"" + std::string(word) + "\" is not an integer");
    sizes.push_back(*size);
  }
  if (sizes.size() != ndims)
    throw InputError(name + ": DimSize has " + std::to_string(sizes.size()) + " values for NDims " + std::to_string(ndims));
  return sizes;
}

void check_image(const std::string& name, const Fields& fields) {
  const std::string* object = find(fields, "objecttype");
  if (object && lowercase(*object) != "image")
    throw InputError(name + ": ObjectType \"" + *object + "\" is not Image");
  const std::string* channels = find(fields, "elementnumberofchannels");
  if (channels && parse_integer(*channels) != std::int64_t(1))
    throw InputError(name + ": ElementNumberOfChannels " + *channels + ": Strata reads one channel");
  if (!flag(fields, name, "binarydata", true))
    throw InputError(name + ": BinaryData = False (text data) is not supported");
}

void set_spacing_from(VolumeFileInfo& info, const std::string& name, const Fields& fields, std::size_t ndims) {
  const char* keys[] = {"elementspacing", "elementsize"};
  for (const char* key : keys) {
    const std::string* text = find(fields, key);
    if (!text) continue;
    std::vector<double> values = numbers(name, key, *text, ndims);
    glm::dvec3 spacing(1.0);
    for (std::size_t i = 0; i < std::min<std::size_t>(3, ndims); ++i) spacing[int(i)] = values[i];
    set_spacing(info, name, spacing);
    return;
  }
}

void set_value_range(VolumeFileInfo& info, const Fields& fields) {
  const std::string* lo = find(fields, "elementmin");
  const std::string* hi = find(fields, "elementmax");
  if (!lo || !hi) return;
  std::optional<double> a = parse_number(*lo), b = parse_number(*hi);
  if (a && b && std::isfinite(*a) && std::isfinite(*b) && *b > *a) info.value_range = glm::dvec2(*a, *b);
}

void set_location(VolumeFileInfo& info, const std::string& name, const Fields& fields, const TextHeader& header) {
  const std::string& file = required(fields, name, "elementdatafile", "ElementDataFile");
  info.data.encoding = flag(fields, name, "compresseddata", false) ? Encoding::zlib : Encoding::raw;
  bool msb = flag(fields, name, "binarydatabyteordermsb", flag(fields, name, "elementbyteordermsb", false));
  info.data.byte_order = msb ? ByteOrder::big : ByteOrder::little;
  std::uint64_t total = std::uint64_t(info.time_steps) * info.time_step_bytes;
  info.data.stream_bytes = total;
  if (lowercase(file) == "local") {
    info.data.file = info.file;
    info.data.stream_start = header.bytes;
    return;
  }
  if (split_words(file).size() != 1 || lowercase(file) == "list")
    throw InputError(name + ": ElementDataFile \"" + file + "\": lists and patterns of data files are not supported");
  info.data.file = data_file_beside(info.file, file);
  const std::string* skip = find(fields, "headersize");
  std::optional<std::int64_t> bytes = skip ? parse_integer(*skip) : std::int64_t(0);
  if (!bytes || *bytes < -1) throw InputError(name + ": HeaderSize \"" + *skip + "\" must be an integer >= -1");
  if (*bytes >= 0) {
    info.data.stream_start = std::uint64_t(*bytes);
    return;
  }
  if (info.data.encoding != Encoding::raw) throw InputError(name + ": HeaderSize -1 needs uncompressed data");
  std::uint64_t size = input_file_size(info.data.file, name + ": data file " + info.data.file.string(), "volume file");
  if (size < total)
    throw InputError(name + ": data file " + info.data.file.string() + ": size " + std::to_string(size) +
                     " bytes, less than the " + std::to_string(total) + " bytes of data the header describes");
  info.data.stream_start = size - total;
}

}  // namespace

VolumeFileInfo read_metaimage_info(const std::filesystem::path& file) {
  const std::string name = file.string();
  TextHeader header = read_text_header(file, name, is_data_file_line);
  Fields fields = parse_fields(name, header);
  check_image(name, fields);
  VolumeFileInfo info;
  info.format = FileFormat::metaimage;
  info.file = file;
  std::optional<std::int64_t> ndims = parse_integer(required(fields, name, "ndims", "NDims"));
  if (!ndims || *ndims < 1 || *ndims > 4)
    throw InputError(name + ": NDims \"" + fields.at("ndims") + "\": Strata reads 1 to 4 dimensions");
  set_stored_type(info, name, parse_type(name, required(fields, name, "elementtype", "ElementType")));
  set_dims(info, name, parse_sizes(name, required(fields, name, "dimsize", "DimSize"), std::size_t(*ndims)));
  set_spacing_from(info, name, fields, std::size_t(*ndims));
  set_value_range(info, fields);
  set_location(info, name, fields, header);
  return info;
}

}  // namespace strata
