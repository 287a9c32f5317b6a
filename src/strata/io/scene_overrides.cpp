#include "strata/io/scene_overrides.hpp"

#include <cmath>

#include "strata/core/number_text.hpp"

namespace strata {
namespace {

// The ranges the scene parser enforces on the same keys (io/scene_json.cpp).
void check_integer(const std::optional<int>& value, const char* field, int lo, int hi, OverrideStyle style) {
  if (value && (*value < lo || *value > hi))
    throw InputError(override_name(field, style) + ": must be in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got " + std::to_string(*value));
}

void check_positive(const std::optional<double>& value, const char* field, OverrideStyle style) {
  if (value && !(std::isfinite(*value) && *value > 0.0))
    throw InputError(override_name(field, style) + ": must be a finite number > 0, got " + number_text(*value));
}

void check_overrides(const SceneOverrides& o, OverrideStyle style) {
  check_integer(o.width, "width", 1, 16384, style);
  check_integer(o.height, "height", 1, 16384, style);
  check_integer(o.max_level, "max_level", 0, 3, style);
  check_positive(o.step, "step", style);
  check_positive(o.tolerance, "tolerance", style);
  check_positive(o.level_tolerance, "level_tolerance", style);
  check_positive(o.eye_separation, "eye_separation", style);
  check_positive(o.convergence, "convergence", style);
  if (o.ert_transmittance && !(*o.ert_transmittance >= 0.0 && *o.ert_transmittance < 1.0))
    throw InputError(override_name("ert_transmittance", style) + ": must be in [0, 1), got " +
                     number_text(*o.ert_transmittance));
}

}  // namespace

std::string override_name(const char* field, OverrideStyle style) {
  std::string name = field;
  if (style == OverrideStyle::keyword) return name + "=";
  for (char& c : name)
    if (c == '_') c = '-';
  return "--" + name;
}

void apply_overrides(Scene& scene, const SceneOverrides& o, OverrideStyle style) {
  check_overrides(o, style);
  if (o.width) scene.width = *o.width;
  if (o.height) scene.height = *o.height;
  if (o.step) scene.render.step = *o.step;
  if (o.ert_transmittance) scene.render.ert_transmittance = *o.ert_transmittance;
  if (o.max_level) scene.render.max_level = *o.max_level;
  if (o.level_tolerance) scene.render.level_tolerance = *o.level_tolerance;
  if (o.tolerance) scene.render.tolerance = *o.tolerance;
  // An override that fixes what a scene's tolerance would choose turns the choice off: the program's
  // settings beat the file's.
  if (o.step || o.ert_transmittance || o.preintegration || o.max_level || o.level_tolerance)
    scene.render.tolerance = 0.0;
  if (o.skipping) scene.render.skipping = *o.skipping;
  if (o.shading) scene.render.shading = *o.shading;
  if (o.preintegration) scene.render.preintegration = *o.preintegration;
  if (o.filter) scene.render.filter = *o.filter;
  if (o.stereo) scene.stereo.mode = *o.stereo;
  if (o.eye_separation) scene.stereo.eye_separation = *o.eye_separation;
  if (o.convergence) scene.stereo.convergence = *o.convergence;
  if (scene.stereo.mode != StereoMode::mono && scene.camera.projection != Projection::perspective)
    throw InputError(override_name("stereo", style) + ": stereo needs a perspective camera");
}

SettingNames override_setting_names(const std::string& scene_file, const SceneOverrides& o, OverrideStyle style) {
  SettingNames names(scene_file);
  auto name = [&](const auto& value, const char* key, const char* field) {
    if (value) names.set_by_flag(key, override_name(field, style));
  };
  name(o.width, "image.width", "width");
  name(o.height, "image.height", "height");
  name(o.step, "render.step", "step");
  name(o.ert_transmittance, "render.ert_transmittance", "ert_transmittance");
  name(o.tolerance, "render.tolerance", "tolerance");
  name(o.max_level, "render.max_level", "max_level");
  name(o.level_tolerance, "render.level_tolerance", "level_tolerance");
  name(o.eye_separation, "stereo.eye_separation", "eye_separation");
  name(o.convergence, "stereo.convergence", "convergence");
  return names;
}

}  // namespace strata
