#include "strata/io/camera_path_file.hpp"

#include <nlohmann/json.hpp>

#include "strata/core/errors.hpp"
#include "strata/io/input_file.hpp"
#include "strata/io/scene_file.hpp"
#include "strata/io/strict_json.hpp"

namespace strata {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& name, const std::string& key, const std::string& message) {
  throw InputError(name + ": " + (key.empty() ? "" : key + ": ") + message);
}

Keyframe parse_keyframe(const json& j, const std::string& name, const std::string& key) {
  if (!j.is_object()) fail(name, key, std::string("expected an object, got ") + j.type_name());
  for (const auto& item : j.items())
    if (item.key() != "camera" && item.key() != "stereo") fail(name, key + "." + item.key(), "unknown key");
  if (!j.contains("camera")) fail(name, key + ".camera", "missing (required)");
  Keyframe keyframe;
  keyframe.camera = parse_scene_camera(j["camera"], name, key + ".");
  if (j.contains("stereo")) keyframe.stereo = parse_scene_stereo(j["stereo"], name, key + ".");
  // As a scene: parallax needs an eye point.
  if (keyframe.stereo.mode != StereoMode::mono && keyframe.camera.projection != Projection::perspective)
    fail(name, key + ".stereo.mode", "stereo needs a perspective camera");
  return keyframe;
}

json vec3_json(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

json keyframe_json(const Keyframe& key) {
  const Camera& c = key.camera;
  json camera = {{"projection", c.projection == Projection::perspective ? "perspective" : "orthographic"},
                 {"eye", vec3_json(c.eye)},
                 {"target", vec3_json(c.target)},
                 {"up", vec3_json(c.up)}};
  if (c.projection == Projection::perspective)
    camera["fov_y_deg"] = c.fov_y_deg;
  else
    camera["height"] = c.ortho_height;
  json keyframe = {{"camera", camera}};
  const StereoSettings& s = key.stereo;
  if (s.mode == StereoMode::mono && !s.eye_separation && !s.convergence) return keyframe;
  json stereo = {{"mode", to_string(s.mode)}};
  if (s.eye_separation) stereo["eye_separation"] = *s.eye_separation;
  if (s.convergence) stereo["convergence"] = *s.convergence;
  keyframe["stereo"] = stereo;
  return keyframe;
}

}  // namespace

CameraPath parse_camera_path(const std::string& text, const std::string& name) {
  const json j = parse_strict_json(text, name);
  if (!j.is_object()) fail(name, "", std::string("expected a JSON object, got ") + j.type_name());
  for (const auto& item : j.items())
    if (item.key() != "keyframes") fail(name, item.key(), "unknown key");
  if (!j.contains("keyframes")) fail(name, "keyframes", "missing (required)");
  const json& keys = j["keyframes"];
  if (!keys.is_array()) fail(name, "keyframes", std::string("expected an array, got ") + keys.type_name());
  if (keys.empty()) fail(name, "keyframes", "no keyframes; a path needs at least one (one is a still)");
  if (keys.size() > std::size_t(kMaxKeyframes))
    fail(name, "keyframes", std::to_string(keys.size()) + " keyframes, at most " + std::to_string(kMaxKeyframes));
  CameraPath path;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string key = "keyframes[" + std::to_string(i) + "]";
    path.keyframes.push_back(parse_keyframe(keys[i], name, key));
    // Between an orthographic and a perspective keyframe no camera is both.
    if (path.keyframes.back().camera.projection != path.keyframes.front().camera.projection)
      fail(name, key + ".camera.projection", "differs from keyframes[0]'s; a path keeps one projection");
  }
  return path;
}

CameraPath load_camera_path(const std::filesystem::path& file) {
  const std::string name = file.string();
  return parse_camera_path(read_input_file(file, name, "camera path file"), name);
}

std::string camera_path_text(const CameraPath& path) {
  std::string text = "{\"keyframes\": [\n";
  for (std::size_t i = 0; i < path.keyframes.size(); ++i)
    text += "  " + keyframe_json(path.keyframes[i]).dump() + (i + 1 < path.keyframes.size() ? ",\n" : "\n");
  return text + "]}\n";
}

}  // namespace strata
