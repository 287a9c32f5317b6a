// The scene file format (docs/scene.md): strict parsing, so that a typo is an error that names its key
// rather than a silently ignored setting.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "strata/io/input_file.hpp"
#include "strata/io/patient_camera.hpp"
#include "strata/core/number_text.hpp"
#include "strata/core/scene.hpp"
#include "strata/io/strict_json.hpp"
#include "strata/io/volume_file.hpp"
#include "strata/core/volume_generators.hpp"
#include "strata/io/volume_sequence.hpp"
#include "strata/io/scene_file.hpp"

namespace strata {

namespace {

using nlohmann::json;

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

bool contains(std::initializer_list<std::string_view> keys, const std::string& key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// Reads typed values out of JSON, each error one line: "<origin>: <key path>: <what is wrong>".
class Reader {
 public:
  // `prefix` goes before every key path: a camera path file's "keyframes[2]." (its cameras are
  // scene cameras, named as the scene names them, under their keyframe).
  explicit Reader(std::string origin, std::string prefix = {}) : origin_(std::move(origin)), prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(origin_ + ": " + prefix_ + (path.empty() ? "" : path + ": ") + message);
  }

  void expect_object(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, std::string("expected an object, got ") + j.type_name());
  }

  void allow_keys(const json& j, const std::string& path, std::initializer_list<std::string_view> keys) const {
    expect_object(j, path);
    for (const auto& item : j.items()) {
      if (!contains(keys, item.key())) fail(join(path, item.key()), "unknown key");
    }
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, std::string("expected a number, got ") + j.type_name());
    double x = j.get<double>();
    if (!std::isfinite(x)) fail(path, "must be a finite number");
    return x;
  }

  double positive(const json& j, const std::string& path) const {
    double x = number(j, path);
    if (!(x > 0.0)) fail(path, "must be > 0, got " + j.dump());
    return x;
  }

  // [lo, hi], or [lo, hi) when open_hi.
  double in_range(const json& j, const std::string& path, double lo, double hi, bool open_hi = false) const {
    double x = number(j, path);
    bool ok = x >= lo && (open_hi ? x < hi : x <= hi);
    if (!ok) fail(path, "must be in [" + number_text(lo) + ", " + number_text(hi) + (open_hi ? ")" : "]") +
                            ", got " + j.dump());
    return x;
  }

  int integer(const json& j, const std::string& path, int lo, int hi) const {
    if (!j.is_number_integer())
      fail(path, "expected an integer, got " + (j.is_number() ? j.dump() : std::string(j.type_name())));
    // Parsed non-negative integers are unsigned (and may exceed int64); integers built in code are signed.
    bool fits = !j.is_number_unsigned() || j.get<std::uint64_t>() <= std::uint64_t(std::max(hi, 0));
    std::int64_t value = fits ? j.get<std::int64_t>() : 0;
    if (!fits || value < lo || value > hi) {
      fail(path, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
    }
    return int(value);
  }

  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, std::string("expected a string, got ") + j.type_name());
    return j.get<std::string>();
  }

  const json& array(const json& j, const std::string& path, std::size_t size, const std::string& shape) const {
    if (!j.is_array() || (size != 0 && j.size() != size)) fail(path, "expected " + shape);
    return j;
  }

  glm::dvec3 vec3(const json& j, const std::string& path) const {
    array(j, path, 3, "[x, y, z], three numbers");
    return {number(j[0], index(path, 0)), number(j[1], index(path, 1)), number(j[2], index(path, 2))};
  }

 private:
  std::string origin_;
  std::string prefix_;
};

VoxelType parse_voxel_type(const Reader& r, const json& j, const std::string& path) {
  std::string name = r.string(j, path);
  for (VoxelType t : all_voxel_types) {
    if (to_string(t) == name) return t;
  }
  r.fail(path, "unknown voxel type \"" + name + "\", expected uint8, int8, uint16, int16 or float32");
}

Generator parse_generator(const Reader& r, const json& j, const std::string& path) {
  std::string name = r.string(j, path);
  if (name == "marschner-lobb") return Generator::marschner_lobb;
  if (name == "constant") return Generator::constant;
  if (name == "sphere") return Generator::sphere;
  if (name == "blobs") return Generator::blobs;
  r.fail(path, "unknown generator \"" + name + "\", expected marschner-lobb, constant, sphere or blobs");
}

std::string dims_text(glm::ivec3 d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

glm::ivec3 parse_dims(const Reader& r, const json& j, const std::string& path, VoxelType type) {
  r.array(j, path, 3, "[x, y, z], three integers");
  glm::ivec3 dims;
  for (int i = 0; i < 3; ++i) dims[i] = r.integer(j[std::size_t(i)], index(path, std::size_t(i)), 1, 65536);
  std::uint64_t bytes = volume_bytes(dims, type);
  if (bytes > max_volume_bytes) {
    r.fail(path, dims_text(dims) + " voxels of " + to_string(type) + " need " + std::to_string(bytes) +
                     " bytes, more than the 16 GiB limit");
  }
  return dims;
}

void check_volume_keys(const Reader& r, const json& j, const VolumeSource& source) {
  r.allow_keys(j, "volume", {"generator", "file", "files", "dims", "type", "range", "value", "value_inside",
                             "value_outside", "radius", "variable", "time_step", "time_steps"});
  auto allowed = [&](const std::string& key) {
    if (key == "generator" || key == "file" || key == "files" || key == "dims" || key == "type") return true;
    if (!source.generator)
      return key == "range" || key == "variable" || key == "time_step" || (key == "time_steps" && j.contains("files"));
    switch (*source.generator) {
      case Generator::marschner_lobb: return false;
      case Generator::constant: return key == "value";
      case Generator::sphere: return key == "value_inside" || key == "value_outside" || key == "radius";
      case Generator::blobs: return key == "time_steps" || key == "time_step";
    }
    return false;
  };
  for (const auto& item : j.items()) {
    if (allowed(item.key())) continue;
    std::string owner = source.generator ? "the " + j["generator"].get<std::string>() + " generator" : "a file volume";
    r.fail(join("volume", item.key()), "not a key of " + owner);
  }
}

void parse_generator_values(const Reader& r, const json& j, VolumeSource& source) {
  if (j.contains("value")) source.value = r.in_range(j["value"], "volume.value", 0.0, 1.0);
  if (j.contains("value_inside")) source.value_inside = r.in_range(j["value_inside"], "volume.value_inside", 0.0, 1.0);
  if (j.contains("value_outside"))
    source.value_outside = r.in_range(j["value_outside"], "volume.value_outside", 0.0, 1.0);
  if (j.contains("radius")) {
    source.radius = r.number(j["radius"], "volume.radius");
    if (source.radius < 0.0) r.fail("volume.radius", "must be >= 0, got " + j["radius"].dump());
  }
}

// Any voxel type takes a range, in the file's rescaled units (volume_file.hpp: Rescale).
glm::dvec2 parse_range(const Reader& r, const json& j) {
  r.array(j, "volume.range", 2, "[lo, hi], two numbers");
  glm::dvec2 range(r.number(j[0], "volume.range[0]"), r.number(j[1], "volume.range[1]"));
  if (!(range.y > range.x)) r.fail("volume.range", "needs hi > lo, got " + j.dump());
  return range;
}

std::filesystem::path resolve_file(const Reader& r, const json& j, const std::filesystem::path& origin,
                                   const std::string& key = "volume.file") {
  std::string name = r.string(j, key);
  if (name.empty()) r.fail(key, "must not be empty");
  return std::filesystem::absolute(origin.parent_path() / std::filesystem::path(name)).lexically_normal();
}

// "files": a pattern and "time_steps": [first, last], the step numbers it is formatted with.
void parse_file_pattern(const Reader& r, const json& j, const std::filesystem::path& origin, VolumeSource& source) {
  source.files = resolve_file(r, j["files"], origin, "volume.files");
  try {
    format_step_pattern(source.files.string(), 0);
  } catch (const std::invalid_argument& e) {
    r.fail("volume.files", e.what());
  }
  if (!j.contains("time_steps")) r.fail("volume.time_steps", "missing: \"files\" needs [first, last] step numbers");
  r.array(j["time_steps"], "volume.time_steps", 2, "[first, last], two integers");
  int first = r.integer(j["time_steps"][0], "volume.time_steps[0]", 0, 99999999);
  int last = r.integer(j["time_steps"][1], "volume.time_steps[1]", first, first + 99999);
  source.file_steps = {first, last};
  source.steps = last - first + 1;
}

// A file whose name says its format (a header gives dims and type) takes neither from the scene; only
// NetCDF files have variables. Other names are raw files, described by "dims" and "type" or a sidecar.
void check_file_keys(const Reader& r, const json& j, const std::filesystem::path& file) {
  std::optional<FileFormat> format = format_from_name(file);
  for (const char* key : {"dims", "type"})
    if (format && j.contains(key))
      r.fail(join("volume", key), "not a key of a " + to_string(*format) + " file: its header gives dims and type");
  if (format && *format != FileFormat::netcdf && j.contains("variable"))
    r.fail("volume.variable", "only NetCDF files have variables, this is a " + to_string(*format) + " file");
  if (!j.contains("dims") && j.contains("type"))
    r.fail("volume.dims", "missing: a raw file described by \"type\" needs \"dims\" too");
}

void parse_file_values(const Reader& r, const json& j, VolumeSource& source) {
  if (j.contains("variable")) {
    source.variable = r.string(j["variable"], "volume.variable");
    if (source.variable.empty()) r.fail("volume.variable", "must not be empty");
  }
  if (j.contains("time_step")) source.time_step = r.integer(j["time_step"], "volume.time_step", 0, 65535);
  source.time_step_given = j.contains("time_step");
}

void parse_time_steps(const Reader& r, const json& j, VolumeSource& source) {
  if (source.generator == Generator::blobs) {
    source.steps = 16;
    if (j.contains("time_steps")) source.steps = r.integer(j["time_steps"], "volume.time_steps", 1, 100000);
  }
  if ((source.generator || !source.files.empty()) && source.time_step >= source.steps)
    r.fail("volume.time_step", "must be below the " + std::to_string(source.steps) + " time steps, got " +
                                   std::to_string(source.time_step));
}

VolumeSource parse_volume(const Reader& r, const json& j, const std::filesystem::path& origin) {
  r.expect_object(j, "volume");
  VolumeSource source;
  bool has_generator = j.contains("generator"), has_files = j.contains("files");
  bool has_file = j.contains("file") || has_files;
  if (has_generator == has_file || (j.contains("file") && has_files))
    r.fail("volume", "needs exactly one of \"generator\", \"file\" or \"files\"");
  if (has_generator) source.generator = parse_generator(r, j["generator"], "volume.generator");
  check_volume_keys(r, j, source);
  if (j.contains("file")) source.file = resolve_file(r, j["file"], origin);
  if (has_files) parse_file_pattern(r, j, origin, source);
  if (has_file) check_file_keys(r, j, has_files ? source.files : source.file);
  if (j.contains("type")) source.type = parse_voxel_type(r, j["type"], "volume.type");
  bool described = has_generator || j.contains("dims");  // dims and type from the scene, not a header
  if (has_generator && !j.contains("dims")) r.fail("volume.dims", "missing (required)");
  if (described) source.dims = parse_dims(r, j["dims"], "volume.dims", source.type);
  if (j.contains("range"))
    source.range = parse_range(r, j["range"]);
  parse_file_values(r, j, source);
  parse_generator_values(r, j, source);
  parse_time_steps(r, j, source);
  return source;
}

ControlPoint parse_point(const Reader& r, const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 5 || !std::all_of(j.begin(), j.end(), [](const json& x) { return x.is_number(); }))
    r.fail(path, "expected [v, r, g, b, sigma]");
  ControlPoint p;
  p.value = r.number(j[0], index(path, 0));
  p.color = {r.number(j[1], index(path, 1)), r.number(j[2], index(path, 2)), r.number(j[3], index(path, 3))};
  p.sigma = r.number(j[4], index(path, 4));
  return p;
}

// `"values": "volume"`: the points' values are the volume's own (rescaled: HU for CT), not normalized.
// They become normalized through volume.range, which defaults to [first point, last point]; the
// volume then maps that range as any range. So the rule stays in one place, the value map.
void points_from_volume_values(const Reader& r, const std::string& path, std::vector<ControlPoint>& points,
                               VolumeSource& volume) {
  if (volume.generator)
    r.fail("transfer_function.values", "\"volume\" needs a volume file or array: a generator's values are normalized");
  if (!volume.range) {
    if (points.size() < 2 || !(points.back().value > points.front().value))
      r.fail(path, "with \"values\": \"volume\" and no volume.range, needs at least two points, increasing");
    volume.range = glm::dvec2(points.front().value, points.back().value);
  }
  const glm::dvec2 range = *volume.range;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double& v = points[i].value;
    if (v < range.x || v > range.y)
      r.fail(index(path, i), "value " + number_text(v) + " is outside volume.range " + vector_text(range));
    // The ends exactly: a point at the range's end must be v = 0 or 1 after rounding too.
    v = v == range.y ? 1.0 : (v - range.x) / (range.y - range.x);
  }
}

TransferFunction parse_transfer_function(const Reader& r, const json& j, const TransferFunction& fallback,
                                         VolumeSource& volume) {
  r.allow_keys(j, "transfer_function", {"points", "values"});
  bool volume_values = false;
  if (j.contains("values")) {
    const std::string values = r.string(j["values"], "transfer_function.values");
    if (values != "normalized" && values != "volume")
      r.fail("transfer_function.values", "unknown \"" + values + "\", expected normalized or volume");
    volume_values = values == "volume";
  }
  if (!j.contains("points")) {
    if (volume_values) r.fail("transfer_function.points", "missing: \"values\" says what the points' values are");
    return fallback;
  }
  const std::string path = "transfer_function.points";
  const json& rows = r.array(j["points"], path, 0, "an array of [v, r, g, b, sigma] rows");
  if (rows.empty()) r.fail(path, "needs at least one point");
  std::vector<ControlPoint> points;
  for (std::size_t i = 0; i < rows.size(); ++i) points.push_back(parse_point(r, rows[i], index(path, i)));
  if (volume_values) points_from_volume_values(r, path, points, volume);
  try {
    return TransferFunction(std::move(points));
  } catch (const TransferFunctionError& e) {
    r.fail(e.point() == TransferFunctionError::no_point ? path : index(path, e.point()), e.reason());
  }
}

Projection parse_projection(const Reader& r, const json& j) {
  std::string name = r.string(j, "camera.projection");
  if (name == "perspective") return Projection::perspective;
  if (name == "orthographic") return Projection::orthographic;
  r.fail("camera.projection", "unknown projection \"" + name + "\", expected perspective or orthographic");
}

// The camera as camera_rays will see it; its message starts with the key.
void check_camera_geometry(const Reader& r, const Camera& camera) {
  if (std::string problem = camera_problem(camera); !problem.empty()) r.fail("", problem);
}

// `space` null: a camera in the volume's frame only (a camera path's), without the "space" key.
Camera parse_camera(const Reader& r, const json& j, CameraSpace* space = nullptr) {
  if (space != nullptr)
    r.allow_keys(j, "camera", {"projection", "eye", "target", "up", "fov_y_deg", "height", "space"});
  else
    r.allow_keys(j, "camera", {"projection", "eye", "target", "up", "fov_y_deg", "height"});
  if (space != nullptr && j.contains("space")) {
    const std::string name = r.string(j["space"], "camera.space");
    if (name == "volume") *space = CameraSpace::volume;
    else if (name == "LPS") *space = CameraSpace::lps;
    else if (name == "RAS") *space = CameraSpace::ras;
    else r.fail("camera.space", "unknown \"" + name + "\", expected volume, LPS or RAS");
  }
  Camera camera;
  if (j.contains("projection")) camera.projection = parse_projection(r, j["projection"]);
  bool perspective = camera.projection == Projection::perspective;
  if (!perspective && j.contains("fov_y_deg")) r.fail("camera.fov_y_deg", "not a key of an orthographic camera");
  if (perspective && j.contains("height")) r.fail("camera.height", "not a key of a perspective camera");
  if (j.contains("eye")) camera.eye = r.vec3(j["eye"], "camera.eye");
  if (j.contains("target")) camera.target = r.vec3(j["target"], "camera.target");
  if (j.contains("up")) camera.up = r.vec3(j["up"], "camera.up");
  if (j.contains("fov_y_deg")) {
    camera.fov_y_deg = r.number(j["fov_y_deg"], "camera.fov_y_deg");
    if (!(camera.fov_y_deg > 0.0 && camera.fov_y_deg < 180.0))
      r.fail("camera.fov_y_deg", "must be in (0, 180), got " + j["fov_y_deg"].dump());
  }
  if (j.contains("height")) camera.ortho_height = r.positive(j["height"], "camera.height");
  check_camera_geometry(r, camera);
  return camera;
}

void parse_image(const Reader& r, const json& j, Scene& scene) {
  r.allow_keys(j, "image", {"width", "height"});
  if (j.contains("width")) scene.width = r.integer(j["width"], "image.width", 1, 16384);
  if (j.contains("height")) scene.height = r.integer(j["height"], "image.height", 1, 16384);
}

// An on/off key: true or false.
bool parse_switch(const Reader& r, const json& j, const char* key, const std::string& path, bool fallback) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_boolean()) r.fail(path, "must be true or false");
  return j[key].get<bool>();
}

// render.crop: {"min": [x, y, z], "max": [x, y, z]}, world coordinates. Whether min < max is
// clipping_problem's to say (scene_checks.cpp), for the flag and the key alike.
CropBox parse_crop(const Reader& r, const json& j) {
  r.allow_keys(j, "render.crop", {"min", "max"});
  if (!j.contains("min") || !j.contains("max")) r.fail("render.crop", "needs both \"min\" and \"max\"");
  return {r.vec3(j["min"], "render.crop.min"), r.vec3(j["max"], "render.crop.max")};
}

// render.clip: [{"normal": [x, y, z], "offset": d}, ...], each keeping dot(normal, x) >= d.
std::vector<ClipPlane> parse_clip(const Reader& r, const json& j) {
  if (!j.is_array()) r.fail("render.clip", std::string("expected an array of planes, got ") + j.type_name());
  if (j.size() > std::size_t(kMaxClipPlanes))
    r.fail("render.clip", std::to_string(j.size()) + " planes, at most " + std::to_string(kMaxClipPlanes));
  std::vector<ClipPlane> planes;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string path = index("render.clip", i);
    r.allow_keys(j[i], path, {"normal", "offset"});
    if (!j[i].contains("normal") || !j[i].contains("offset"))
      r.fail(path, "needs both \"normal\" and \"offset\"");
    planes.push_back({r.vec3(j[i]["normal"], path + ".normal"), r.number(j[i]["offset"], path + ".offset")});
  }
  return planes;
}

RenderSettings parse_render(const Reader& r, const json& j) {
  r.allow_keys(j, "render",
               {"step", "ert_transmittance", "background", "skipping", "preintegration", "filter", "tolerance",
                "max_level", "level_tolerance", "crop", "clip"});
  RenderSettings render;
  if (j.contains("tolerance")) {
    render.tolerance = r.positive(j["tolerance"], "render.tolerance");
    // The tolerance chooses these itself: a scene that also fixes one would have it silently ignored.
    for (const char* chosen : {"step", "ert_transmittance", "preintegration", "max_level", "level_tolerance"})
      if (j.contains(chosen))
        r.fail("render.tolerance", std::string("chooses render.") + chosen + " itself; give one of the two");
  }
  if (j.contains("step")) render.step = r.positive(j["step"], "render.step");
  if (j.contains("ert_transmittance"))
    render.ert_transmittance = r.in_range(j["ert_transmittance"], "render.ert_transmittance", 0.0, 1.0, true);
  if (j.contains("background")) {
    const json& b = r.array(j["background"], "render.background", 4, "[r, g, b, a], four numbers");
    for (std::size_t i = 0; i < 4; ++i)
      render.background[int(i)] = r.in_range(b[i], index("render.background", i), 0.0, 1.0);
  }
  if (j.contains("max_level")) render.max_level = r.integer(j["max_level"], "render.max_level", 0, 3);
  if (j.contains("level_tolerance")) render.level_tolerance = r.positive(j["level_tolerance"], "render.level_tolerance");
  render.skipping = parse_switch(r, j, "skipping", "render.skipping", render.skipping);
  render.preintegration = parse_switch(r, j, "preintegration", "render.preintegration", render.preintegration);
  if (j.contains("filter")) {
    std::string filter = r.string(j["filter"], "render.filter");
    if (filter != "linear" && filter != "cubic")
      r.fail("render.filter", "must be \"linear\" or \"cubic\", got \"" + filter + "\"");
    render.filter = filter == "cubic" ? Filter::cubic : Filter::linear;
  }
  if (j.contains("crop")) render.clip.crop = parse_crop(r, j["crop"]);
  if (j.contains("clip")) render.clip.planes = parse_clip(r, j["clip"]);
  return render;
}

// "lighting": the Blinn-Phong coefficients; its presence turns shading on.
Lighting parse_lighting(const Reader& r, const json& j) {
  r.expect_object(j, "lighting");
  r.allow_keys(j, "lighting", {"ambient", "diffuse", "specular", "shininess"});
  Lighting lighting;
  if (j.contains("ambient")) lighting.ambient = r.in_range(j["ambient"], "lighting.ambient", 0.0, 1e3);
  if (j.contains("diffuse")) lighting.diffuse = r.in_range(j["diffuse"], "lighting.diffuse", 0.0, 1e3);
  if (j.contains("specular")) lighting.specular = r.in_range(j["specular"], "lighting.specular", 0.0, 1e3);
  if (j.contains("shininess")) lighting.shininess = r.in_range(j["shininess"], "lighting.shininess", 1.0, 1e4);
  return lighting;
}

StereoSettings parse_stereo(const Reader& r, const json& j) {
  r.allow_keys(j, "stereo", {"mode", "eye_separation", "convergence"});
  StereoSettings stereo;
  if (j.contains("mode")) {
    try {
      stereo.mode = parse_stereo_mode(r.string(j["mode"], "stereo.mode"));
    } catch (const std::invalid_argument& e) {
      r.fail("stereo.mode", e.what());
    }
  }
  if (j.contains("eye_separation"))
    stereo.eye_separation = r.in_range(j["eye_separation"], "stereo.eye_separation", 0.0, 1e30);
  if (j.contains("convergence")) stereo.convergence = r.positive(j["convergence"], "stereo.convergence");
  return stereo;
}

glm::dvec3 parse_spacing(const Reader& r, const json& j) {
  r.array(j, "spacing", 3, "[x, y, z], three positive numbers");
  return {r.positive(j[0], "spacing[0]"), r.positive(j[1], "spacing[1]"), r.positive(j[2], "spacing[2]")};
}

// Everything but the volume's source. The camera's space is returned, for parse_scene to take the
// camera into the volume's frame once it knows the file.
CameraSpace parse_scene_settings(const Reader& r, const json& json, Scene& scene) {
  CameraSpace space = CameraSpace::volume;
  if (json.contains("spacing")) scene.spacing = parse_spacing(r, json["spacing"]);
  scene.spacing_from_scene = json.contains("spacing");
  if (json.contains("transfer_function"))
    scene.transfer_function =
        parse_transfer_function(r, json["transfer_function"], scene.transfer_function, scene.volume);
  if (json.contains("camera")) scene.camera = parse_camera(r, json["camera"], &space);
  if (json.contains("image")) parse_image(r, json["image"], scene);
  if (json.contains("render")) scene.render = parse_render(r, json["render"]);
  if (json.contains("stereo")) scene.stereo = parse_stereo(r, json["stereo"]);
  if (json.contains("lighting")) scene.render.lighting = parse_lighting(r, json["lighting"]);
  scene.render.shading = json.contains("lighting");
  if (scene.stereo.mode != StereoMode::mono && scene.camera.projection != Projection::perspective)
    r.fail("stereo.mode", "stereo needs a perspective camera");
  return space;
}

// A camera in patient coordinates, taken into the volume's frame through the file's pose: read from
// its header here, once, so that everything after the scene works in one frame.
void camera_from_patient_space(const Reader& r, Scene& scene, CameraSpace space, const std::string& origin) {
  if (space == CameraSpace::volume) return;
  if (scene.volume.file.empty() && scene.volume.files.empty())
    r.fail("camera.space", "patient coordinates need a volume file whose header gives its pose");
  if (scene.spacing_from_scene)
    r.fail("camera.space", "patient coordinates take the file's own spacing; remove the scene's \"spacing\"");
  scene.volume.right_handed = true;
  const VolumeFileInfo info = volume_file_info(single_file_source(scene.volume));
  scene.camera = camera_in_volume_frame(scene.camera, space, info, origin);
  check_camera_geometry(r, scene.camera);
}

void check_top_level(const Reader& r, const json& json) {
  if (!json.is_object()) r.fail("", std::string("expected a JSON object, got ") + json.type_name());
  r.allow_keys(json, "", {"volume", "spacing", "transfer_function", "camera", "image", "render", "stereo", "lighting"});
}

}  // namespace

Scene parse_scene(const nlohmann::json& json, const std::filesystem::path& origin) {
  Reader r(origin.string());
  check_top_level(r, json);
  if (!json.contains("volume")) r.fail("volume", "missing (required)");
  Scene scene;
  scene.volume = parse_volume(r, json["volume"], origin);
  const CameraSpace space = parse_scene_settings(r, json, scene);
  camera_from_patient_space(r, scene, space, origin.string());
  return scene;
}

Scene parse_scene(const nlohmann::json& json, const std::filesystem::path& origin, const VoxelArray& array) {
  Reader r(origin.string());
  check_top_level(r, json);
  Scene scene;
  scene.volume.type = array.type;
  scene.volume.dims = array.dims;
  if (json.contains("volume")) {
    const nlohmann::json& volume = json["volume"];
    r.expect_object(volume, "volume");
    for (const char* source : {"generator", "file", "files"})
      if (volume.contains(source))
        r.fail(join("volume", source), "the voxels are given as an array, so the scene must not name a volume");
    for (const auto& item : volume.items())
      if (item.key() != "range")
        r.fail(join("volume", item.key()), "not a key of an array's volume, which may hold \"range\" alone");
    if (volume.contains("range")) scene.volume.range = parse_range(r, volume["range"]);
  }
  if (parse_scene_settings(r, json, scene) != CameraSpace::volume)
    r.fail("camera.space", "patient coordinates need a volume file whose header gives its pose, not an array");
  const std::string where = "volume";
  if (array.voxels == nullptr) throw InputError(where + ": the voxel pointer is null");
  if (reinterpret_cast<std::uintptr_t>(array.voxels) % voxel_size(array.type) != 0)
    throw InputError(where + ": the voxels are not aligned to " + std::to_string(voxel_size(array.type)) +
                     " bytes, as " + to_string(array.type) + " voxels need");
  auto given = std::make_shared<Volume>();
  given->dims = array.dims;
  given->spacing = scene.spacing;
  given->type = array.type;
  if (array.type == VoxelType::float32)
    given->value_range = scene.volume.range.value_or(glm::dvec2(0.0, 1.0));  // a raw file's rule
  else
    given->integer_range = scene.volume.range;
  check_volume_shape(*given, where);
  given->borrowed = {static_cast<const std::byte*>(array.voxels), std::size_t(volume_bytes(array.dims, array.type))};
  check_voxel_values(*given, where);
  scene.volume.given = std::move(given);
  return scene;
}

Camera parse_scene_camera(const nlohmann::json& json, const std::string& origin, const std::string& prefix) {
  return parse_camera(Reader(origin, prefix), json);
}

StereoSettings parse_scene_stereo(const nlohmann::json& json, const std::string& origin, const std::string& prefix) {
  return parse_stereo(Reader(origin, prefix), json);
}

Scene load_scene_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  return parse_scene(parse_strict_json(read_input_file(path, name, "scene file"), name), path);
}

VolumeSource single_file_source(const VolumeSource& source) {
  if (source.files.empty()) return source;
  VolumeSource step = source;
  step.file = step_file(source, source.time_step);
  step.files.clear();
  step.time_step = 0;
  return step;
}

namespace {

Volume make_volume_unchecked(const Scene& scene) {
  const VolumeSource& source = scene.volume;
  if (source.given) return *source.given;  // a copy that borrows the same voxels
  if (source.generator) return generate_volume(source, scene.spacing, source.time_step);
  return load_volume_file(single_file_source(source), scene.spacing, scene.spacing_from_scene);
}

}  // namespace

Volume make_volume(const Scene& scene) {
  // Sizes are checked against host memory before anything large is allocated; an allocation that
  // fails all the same (memory other processes took meanwhile) is still the volume's, and said so.
  try {
    return make_volume_unchecked(scene);
  } catch (const std::bad_alloc&) {
  } catch (const std::length_error&) {
  }
  const VolumeSource& source = scene.volume;
  std::string name = source.generator ? std::string("volume.dims") : single_file_source(source).file.string();
  throw InputError(name + ": the volume does not fit in host memory (an allocation failed)");
}

}  // namespace strata
