#include "strata/io/invesalius_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "strata/io/reader_support.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

namespace {

using nlohmann::json;

constexpr std::size_t block = 512;
constexpr std::uint64_t max_plist_bytes = std::uint64_t(1) << 20;
constexpr int max_plist_depth = 32;

// The subset of XML that property lists use: elements without attributes, a prolog, entities.
class PlistParser {
 public:
  PlistParser(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  json document() {
    skip_prolog();
    json value = element(0);
    skip_space();
    if (!consume("</plist>")) fail("expected </plist>");
    return value;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_ + ": main.plist: " + what + " at byte " + std::to_string(pos_));
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool consume(std::string_view token) {
    if (text_.substr(pos_, token.size()) != token) return false;
    pos_ += token.size();
    return true;
  }
  void skip_past(std::string_view token) {
    std::size_t end = text_.find(token, pos_);
    if (end == std::string_view::npos) fail("unterminated markup");
    pos_ = end + token.size();
  }
  void skip_prolog() {
    for (;;) {
      skip_space();
      if (consume("<?")) skip_past("?>");
      else if (consume("<!--")) skip_past("-->");
      else if (consume("<!")) skip_past(">");
      else break;
    }
    if (!consume("<plist")) fail("expected <plist>");
    skip_past(">");
  }
  std::string tag() {
    skip_space();
    while (consume("<!--")) skip_past("-->"), skip_space();
    if (!consume("<")) fail("expected an element");
    std::size_t end = text_.find('>', pos_);
    if (end == std::string_view::npos) fail("unterminated tag");
    std::string name(text_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return name;
  }
  std::string text_until(std::string_view close) {
    std::size_t end = text_.find(close, pos_);
    if (end == std::string_view::npos) fail("missing " + std::string(close));
    std::string raw(text_.substr(pos_, end - pos_));
    pos_ = end + close.size();
    return unescape(raw);
  }
  static std::string unescape(const std::string& raw) {
    static const std::array<std::pair<std::string_view, char>, 5> entities = {
        {{"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}, {"&quot;", '"'}, {"&apos;", '\''}}};
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      bool replaced = false;
      for (auto [entity, c] : entities)
        if (raw.compare(i, entity.size(), entity) == 0) out += c, i += entity.size() - 1, replaced = true;
      if (!replaced) out += raw[i];
    }
    return out;
  }
  json number(const std::string& text, bool integer) {
    if (integer) {
      if (auto v = parse_integer(text)) return *v;
    } else if (auto v = parse_number(text)) {
      return *v;
    }
    fail("\"" + text + "\" is not a number");
  }
  json dict(int depth) {
    json object = json::object();
    for (;;) {
      std::string t = tag();
      if (t == "/dict") return object;
      if (t != "key") fail("expected <key> in a dict, got <" + t + ">");
      std::string key = text_until("</key>");
      if (object.contains(key)) fail("key \"" + key + "\" appears twice in one dict");
      object[key] = element(depth + 1);
    }
  }
  json array(int depth) {
    json list = json::array();
    for (;;) {
      std::size_t mark = pos_;
      if (tag() == "/array") return list;
      pos_ = mark;
      list.push_back(element(depth + 1));
    }
  }
  json element(int depth) {
    if (depth > max_plist_depth) fail("nested too deeply");
    std::string t = tag();
    if (t == "dict") return dict(depth);
    if (t == "array") return array(depth);
    if (t == "dict/") return json::object();
    if (t == "array/") return json::array();
    if (t == "true/" || t == "false/") return t == "true/";
    if (t == "string/" || t == "data/" || t == "date/") return "";
    if (t == "string" || t == "data" || t == "date") return text_until("</" + t + ">");
    if (t == "integer" || t == "real") return number(text_until("</" + t + ">"), t == "integer");
    fail("unsupported element <" + t + ">");
  }

  std::string_view text_;
  std::string name_;
  std::size_t pos_ = 0;
};

struct TarMember {
  std::uint64_t offset = 0;  // of its data in the decompressed tar
  std::uint64_t size = 0;
};

// A tar size field: octal, or base-256 (GNU) when the high bit of its first byte is set.
std::optional<std::uint64_t> tar_size(const unsigned char* field) {
  std::uint64_t value = 0;
  if (field[0] & 0x80) {
    for (int i = 1; i < 12; ++i) {
      if (value >> 55) return std::nullopt;
      value = value << 8 | field[i];
    }
    return value;
  }
  for (int i = 0; i < 12 && field[i] != 0 && field[i] != ' '; ++i) {
    if (field[i] < '0' || field[i] > '7' || value >> 60) return std::nullopt;
    value = value * 8 + (field[i] - '0');
  }
  return value;
}

// The header checksum (octal, bytes 148 to 155 counted as spaces) tells a tar from other data.
bool checksum_matches(const unsigned char* header) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < block; ++i) sum += (i >= 148 && i < 156) ? unsigned(' ') : header[i];
  unsigned expected = 0;
  int i = 148, digits = 0;
  while (i < 156 && header[i] == ' ') ++i;
  for (; i < 156 && header[i] >= '0' && header[i] <= '7'; ++i, ++digits) expected = expected * 8 + unsigned(header[i] - '0');
  return digits > 0 && sum == expected;
}

std::string base_name(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string member_name(const unsigned char* header) {
  return base_name(std::string(reinterpret_cast<const char*>(header), strnlen(reinterpret_cast<const char*>(header), 100)));
}

// Walks the tar until main.plist has been read and the member it names has been seen.
class TarScan {
 public:
  TarScan(const std::filesystem::path& file, const std::string& name)
      : reader_(file, 0, Encoding::gzip, name), name_(name) {}

  json plist() {
    while (!plist_ || !members_.count(matrix_name())) {
      if (!next()) {
        if (!plist_) throw InputError(name_ + ": not an InVesalius project (no main.plist in the tar)");
        throw InputError(name_ + ": main.plist names \"" + matrix_name() + "\", which the tar does not hold");
      }
    }
    return *plist_;
  }
  const TarMember& matrix() const { return members_.at(matrix_name()); }

 private:
  std::string matrix_name() const {
    if (!plist_ || !plist_->is_object() || !plist_->contains("matrix")) return "matrix.dat";
    const json& m = (*plist_)["matrix"];
    if (!m.is_object() || !m.contains("filename") || !m["filename"].is_string()) return "matrix.dat";
    return base_name(m["filename"].get<std::string>());
  }
  bool next() {
    unsigned char header[block];
    std::size_t got = reader_.read(reinterpret_cast<std::byte*>(header), block);
    if (got < block || std::all_of(header, header + block, [](unsigned char c) { return c == 0; })) return false;
    std::optional<std::uint64_t> size = tar_size(header + 124);
    if (!checksum_matches(header) || !size)
      throw InputError(name_ + ": not a tar archive inside the gzip data (bad header at byte " +
                       std::to_string(reader_.position() - block) + ")");
    std::string member = member_name(header);
    bool regular = header[156] == '0' || header[156] == 0;
    if (regular) members_[member] = {reader_.position(), *size};
    if (regular && member == "main.plist") read_plist(*size);
    else skip(*size);
    skip((block - *size % block) % block);
    return true;
  }
  void read_plist(std::uint64_t size) {
    if (size > max_plist_bytes) throw InputError(name_ + ": main.plist is larger than 1 MiB");
    std::string text(std::size_t(size), '\0');
    if (reader_.read(reinterpret_cast<std::byte*>(text.data()), text.size()) != text.size())
      throw InputError(name_ + ": the tar ends inside main.plist");
    plist_ = parse_plist(text, name_);
  }
  void skip(std::uint64_t n) {
    if (reader_.skip(n) != n) throw InputError(name_ + ": the tar ends inside a member (truncated file)");
  }

  InflateReader reader_;
  std::string name_;
  std::map<std::string, TarMember> members_;
  std::optional<json> plist_;
};

const json& field(const json& object, const std::string& key, const std::string& name) {
  if (!object.is_object() || !object.contains(key)) throw InputError(name + ": main.plist has no \"" + key + "\"");
  return object[key];
}

// numpy dtype names: "int16", or with a byte order, "<i2" and ">i2".
std::pair<StoredType, ByteOrder> parse_dtype(const std::string& name, const json& dtype) {
  if (!dtype.is_string()) throw InputError(name + ": main.plist: matrix dtype is not a string");
  static const std::map<std::string, StoredType> types = {
      {"uint8", StoredType::uint8}, {"u1", StoredType::uint8}, {"int8", StoredType::int8}, {"i1", StoredType::int8},
      {"uint16", StoredType::uint16}, {"u2", StoredType::uint16}, {"int16", StoredType::int16}, {"i2", StoredType::int16},
      {"uint32", StoredType::uint32}, {"u4", StoredType::uint32}, {"int32", StoredType::int32}, {"i4", StoredType::int32},
      {"float32", StoredType::float32}, {"f4", StoredType::float32}, {"float64", StoredType::float64},
      {"f8", StoredType::float64}};
  std::string text = dtype.get<std::string>();
  ByteOrder order = !text.empty() && text[0] == '>' ? ByteOrder::big : ByteOrder::little;
  if (!text.empty() && (text[0] == '<' || text[0] == '>' || text[0] == '|' || text[0] == '=')) text.erase(0, 1);
  auto it = types.find(text);
  if (it == types.end()) unsupported_type(name, "\"" + dtype.get<std::string>() + "\"");
  return {it->second, order};
}

std::vector<double> numbers(const json& list, const std::string& name, const std::string& key) {
  if (!list.is_array() || list.size() != 3) throw InputError(name + ": main.plist: " + key + " is not 3 numbers");
  std::vector<double> values;
  for (const json& v : list) {
    if (!v.is_number()) throw InputError(name + ": main.plist: " + key + " is not 3 numbers");
    values.push_back(v.get<double>());
  }
  return values;
}

void set_geometry(VolumeFileInfo& info, const std::string& name, const json& plist) {
  const json& matrix = field(plist, "matrix", name);
  auto [type, order] = parse_dtype(name, field(matrix, "dtype", name));
  set_stored_type(info, name, type);
  info.data.byte_order = order;
  std::vector<double> shape = numbers(field(matrix, "shape", name), name, "matrix shape");
  for (double s : shape)
    if (s != std::floor(s) || std::abs(s) > 1e9) throw InputError(name + ": main.plist: matrix shape is not integers");
  set_dims(info, name, {std::int64_t(shape[2]), std::int64_t(shape[1]), std::int64_t(shape[0])});
  std::vector<double> spacing = numbers(field(plist, "spacing", name), name, "spacing");
  set_spacing(info, name, glm::dvec3(spacing[0], spacing[1], spacing[2]));
  const json& range = plist.contains("scalar_range") ? plist["scalar_range"] : json();
  if (range.is_array() && range.size() == 2 && range[0].is_number() && range[1].is_number() &&
      range[1].get<double>() > range[0].get<double>())
    info.value_range = glm::dvec2(range[0].get<double>(), range[1].get<double>());
}

}  // namespace

json parse_plist(std::string_view text, const std::string& name) { return PlistParser(text, name).document(); }

VolumeFileInfo read_invesalius_info(const std::filesystem::path& file) {
  const std::string name = file.string();
  TarScan tar(file, name);
  json plist = tar.plist();
  VolumeFileInfo info;
  info.format = FileFormat::invesalius;
  info.file = file;
  set_geometry(info, name, plist);
  const TarMember& matrix = tar.matrix();
  if (matrix.size != info.step_bytes())
    throw InputError(name + ": the tar's matrix data has " + std::to_string(matrix.size) + " bytes, but main.plist's " +
                     shape_text(info.dims, info.stored_type) + " need " + std::to_string(info.step_bytes()));
  info.data.file = file;
  info.data.encoding = Encoding::gzip;
  info.data.offset = matrix.offset;
  return info;
}

}  // namespace strata
