#include "scenes.hpp"

#include <memory>
#include <mutex>
#include <utility>

#include <nanobind/stl/string.h>

#include <strata/io/strict_json.hpp>

namespace strata::python {

vk::Instance& shared_instance() {
  static std::once_flag once;
  static vk::Instance* instance = nullptr;
  std::call_once(once, [] { instance = new vk::Instance(); });
  return *instance;
}

Scene prepared_scene(const SceneRequest& request) {
  const nlohmann::json json = parse_strict_json(request.json, request.origin);
  Scene scene = request.volume ? parse_scene(json, request.origin, voxel_array(*request.volume))
                               : parse_scene(json, request.origin);
  SceneOverrides overrides = request.overrides;
  if (request.stereo) try {
      overrides.stereo = parse_stereo_mode(*request.stereo);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("stereo=: ") + e.what());
    }
  apply_overrides(scene, overrides, OverrideStyle::keyword);
  return scene;
}

SettingNames setting_names(const SceneRequest& request) {
  return override_setting_names(request.origin, request.overrides, OverrideStyle::keyword);
}

nb::dict frame_stats(const FrameStats& stats, const MultiDeviceRenderer& devices) {
  nb::dict d;
  d["render_ms"] = stats.render_ms;
  d["readback_ms"] = stats.readback_ms;
  d["composite_ms"] = stats.composite_ms;
  d["upload_wait_ms"] = stats.upload_wait_ms;
  d["uploaded_bytes"] = stats.uploaded_bytes;
  d["samples"] = stats.samples;
  nb::list events;
  for (const std::string& event : stats.events) events.append(event);
  d["events"] = events;
  d["device"] = devices.device_name();
  d["bricks"] = devices.partition().bricks().size();
  d["empty_bricks"] = devices.empty_bricks();
  d["uploads"] = devices.uploads();
  d["dispatches"] = devices.dispatches();
  return d;
}

nb::list eye_arrays(std::vector<Image>& eyes) {
  nb::list list;
  for (Image& eye : eyes) list.append(image_array(std::move(eye)));
  return list;
}

nb::tuple background_of(const Scene& scene) {
  const glm::dvec4 b = scene.render.background;
  return nb::make_tuple(b.r, b.g, b.b, b.a);
}

nb::dict settings_dict(const RenderSettings& s) {
  nb::dict d;
  d["step"] = s.step;
  d["ert_transmittance"] = s.ert_transmittance;
  d["preintegration"] = s.preintegration;
  d["max_level"] = s.max_level;
  d["skipping"] = s.skipping;
  d["shading"] = s.shading;
  d["filter"] = s.filter == Filter::cubic ? "cubic" : "linear";
  return d;
}

nb::dict tolerance_stats(const ToleranceChoice& choice) {
  nb::dict d;
  d["tolerance"] = choice.tolerance;
  d["estimated_rmse"] = choice.estimated_rmse;
  d["reference"] = choice.reference;
  d["pilot"] = nb::make_tuple(choice.pilot_width, choice.pilot_height);
  d["pilot_renders"] = choice.tried.size();
  d["choose_ms"] = choice.choose_ms;
  return d;
}

}  // namespace strata::python
