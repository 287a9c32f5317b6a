#include "strata/io/sidecar_reader.hpp"

#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "strata/io/input_file.hpp"
#include "strata/io/reader_support.hpp"
#include "strata/core/errors.hpp"
#include "strata/io/strict_json.hpp"

namespace strata {

namespace {

using nlohmann::json;

class Sidecar {
 public:
  Sidecar(const std::filesystem::path& path)
      : name_(path.string()), json_(parse_strict_json(read_input_file(path, name_, "sidecar file"), name_)) {
    if (!json_.is_object()) fail("", "expected a JSON object");
    for (const auto& item : json_.items())
      if (!allowed(item.key())) fail(item.key(), "unknown key");
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(name_ + ": " + (key.empty() ? "" : key + ": ") + what);
  }
  const std::string& name() const { return name_; }
  bool has(const char* key) const { return json_.contains(key); }
  const json& get(const char* key) const {
    if (!json_.contains(key)) fail(key, "missing (required)");
    return json_[key];
  }
  std::string text(const char* key, const char* fallback) const {
    if (!has(key)) return fallback;
    if (!get(key).is_string()) fail(key, "expected a string");
    return get(key).get<std::string>();
  }
  std::int64_t integer(const char* key, std::int64_t fallback, std::int64_t lo) const {
    if (!has(key)) return fallback;
    const json& j = get(key);
    if (!j.is_number_integer() || (j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t(INT64_MAX)) ||
        j.get<std::int64_t>() < lo)
      fail(key, "expected an integer >= " + std::to_string(lo) + ", got " + j.dump());
    return j.get<std::int64_t>();
  }
  std::vector<double> numbers(const char* key, std::size_t count) const {
    const json& j = get(key);
    if (!j.is_array() || j.size() != count) fail(key, "expected " + std::to_string(count) + " numbers");
    std::vector<double> values;
    for (const json& v : j) {
      if (!v.is_number() || !std::isfinite(v.get<double>())) fail(key, "expected " + std::to_string(count) + " numbers");
      values.push_back(v.get<double>());
    }
    return values;
  }

 private:
  static bool allowed(const std::string& key) {
    for (const char* k : {"dims", "type", "spacing", "byte_order", "offset", "encoding", "time_steps", "range", "fill_value"})
      if (key == k) return true;
    return false;
  }
  std::string name_;
  json json_;
};

StoredType parse_type(const Sidecar& s) {
  static const std::map<std::string, StoredType> types = {
      {"uint8", StoredType::uint8},   {"int8", StoredType::int8},     {"uint16", StoredType::uint16},
      {"int16", StoredType::int16},   {"uint32", StoredType::uint32}, {"int32", StoredType::int32},
      {"uint64", StoredType::uint64}, {"int64", StoredType::int64},   {"float32", StoredType::float32},
      {"float64", StoredType::float64}};
  std::string name = s.text("type", "");
  if (!s.has("type")) s.fail("type", "missing (required)");
  auto it = types.find(name);
  if (it == types.end()) unsupported_type(s.name(), "\"" + name + "\"");
  return it->second;
}

std::vector<std::int64_t> parse_dims(const Sidecar& s) {
  const json& j = s.get("dims");
  if (!j.is_array() || j.size() != 3) s.fail("dims", "expected [x, y, z], three integers");
  std::vector<std::int64_t> sizes;
  for (const json& v : j) {
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<std::uint64_t>() > 65536))
      s.fail("dims", "expected [x, y, z], three integers in [1, 65536], got " + j.dump());
    sizes.push_back(v.get<std::int64_t>());
  }
  return sizes;
}

void set_location(VolumeFileInfo& info, const Sidecar& s) {
  std::string order = s.text("byte_order", "little");
  if (order != "little" && order != "big") s.fail("byte_order", "expected \"little\" or \"big\"");
  std::string encoding = s.text("encoding", "raw");
  if (encoding != "raw" && encoding != "gzip") s.fail("encoding", "expected \"raw\" or \"gzip\"");
  info.data.file = info.file;
  info.data.byte_order = order == "big" ? ByteOrder::big : ByteOrder::little;
  info.data.encoding = encoding == "gzip" ? Encoding::gzip : Encoding::raw;
  info.data.offset = std::uint64_t(s.integer("offset", 0, 0));
  info.data.stream_bytes = info.data.offset + std::uint64_t(info.time_steps) * info.time_step_bytes;
}

void set_values(VolumeFileInfo& info, const Sidecar& s) {
  if (s.has("range")) {
    std::vector<double> r = s.numbers("range", 2);
    if (!(r[1] > r[0])) s.fail("range", "needs hi > lo");
    info.value_range = glm::dvec2(r[0], r[1]);
  }
  if (s.has("fill_value")) {
    const json& j = s.get("fill_value");
    if (!j.is_number()) s.fail("fill_value", "expected a number");
    info.fill_value = j.get<double>();
  }
}

}  // namespace

std::filesystem::path sidecar_of(const std::filesystem::path& file) { return file.string() + ".json"; }

VolumeFileInfo read_sidecar_info(const std::filesystem::path& file) {
  Sidecar s(sidecar_of(file));
  VolumeFileInfo info;
  info.format = FileFormat::raw_sidecar;
  info.file = file;
  set_stored_type(info, s.name(), parse_type(s));
  std::vector<std::int64_t> sizes = parse_dims(s);
  std::int64_t steps = s.integer("time_steps", 1, 1);
  if (steps > 1) sizes.push_back(steps);
  set_dims(info, s.name(), sizes);
  if (s.has("spacing")) {
    std::vector<double> v = s.numbers("spacing", 3);
    set_spacing(info, s.name(), glm::dvec3(v[0], v[1], v[2]));
  }
  set_location(info, s);
  set_values(info, s);
  return info;
}

}  // namespace strata
