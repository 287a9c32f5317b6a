#include "scene_renderer.hpp"

#include <chrono>
#include <utility>

#include <nanobind/stl/string.h>

#include <strata/io/strict_json.hpp>

namespace strata::python {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

RendererOptions options_of(const RendererLayout& layout, const Scene& scene) {
  if (layout.devices < 1 || layout.devices > 64)
    throw InputError("devices=: must be in [1, 64], got " + std::to_string(layout.devices));
  if (layout.bricks_per_device < 1 || layout.bricks_per_device > 64)
    throw InputError("bricks_per_device=: must be in [1, 64], got " + std::to_string(layout.bricks_per_device));
  RendererOptions options;
  options.devices = layout.devices;
  options.bricks_per_device = layout.bricks_per_device;
  options.settings = scene.render;
  return options;
}

// The bricks were made for the volume and spacing the renderer was built with.
void check_same_volume(const std::string& base, const std::string& changed, const std::string& origin) {
  const nlohmann::json a = parse_strict_json(base, origin), b = parse_strict_json(changed, origin);
  for (const char* key : {"volume", "spacing"})
    if (a.value(key, nlohmann::json()) != b.value(key, nlohmann::json()))
      throw InputError(std::string(key) + ": a Renderer renders the volume it was made with; make a new one");
}

bool same_points(const TransferFunction& a, const TransferFunction& b) {
  if (a.points().size() != b.points().size()) return false;
  for (std::size_t i = 0; i < a.points().size(); ++i) {
    const ControlPoint &p = a.points()[i], &q = b.points()[i];
    if (p.value != q.value || p.color != q.color || p.sigma != q.sigma) return false;
  }
  return true;
}

}  // namespace

SceneRenderer::SceneRenderer(SceneRequest request, RendererLayout layout)
    : base_(std::move(request)), layout_(layout), scene_(prepared_scene(base_)) {
  const RendererOptions options = options_of(layout_, scene_);
  const SettingNames names = setting_names(base_);
  nb::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  vk::Instance& instance = shared_instance();
  declared_ = preflight_scene(scene_, names, &instance, multi_device_options(options));
  sequence_ = std::make_unique<VolumeSequence>(scene_);
  renderer_ = std::make_unique<Renderer>(instance, *sequence_, scene_.transfer_function, options);
  startup_ms_ = ms_since(start);
}

SceneRenderer::~SceneRenderer() {
  nb::gil_scoped_release release;  // the devices' threads finish without holding Python up
  renderer_.reset();
  sequence_.reset();
}

nb::dict SceneRenderer::render(const std::string& json, const SceneOverrides& overrides,
                               const std::optional<std::string>& stereo) {
  check_same_volume(base_.json, json, base_.origin);
  SceneRequest request{json, base_.origin, base_.volume, overrides, stereo};
  Scene scene = prepared_scene(request);
  // A transfer function in the volume's values (`"values": "volume"`) without volume.range sets the
  // range from its first and last points, and the resident voxels were mapped with the first one.
  if (scene.volume.range != scene_.volume.range)
    throw InputError("transfer_function: its first and last points set volume.range (\"values\": \"volume\"), "
                     "which the volume this Renderer holds was mapped with; give volume.range in the scene, or "
                     "make a new Renderer");
  std::optional<ToleranceChoice> choice;
  Frame frame;
  {
    nb::gil_scoped_release release;
    std::lock_guard lock(mutex_);
    if (!same_points(scene.transfer_function, renderer_->transfer_function()))
      renderer_->set_transfer_function(scene.transfer_function);
    View view = view_of(scene);
    check_scene_numbers(scene, declared_, setting_names(request));  // the volume cannot change
    if (scene.render.tolerance > 0.0) {
      choice = choose_for_tolerance(shared_instance(), *sequence_->load(view.step), scene.transfer_function, view,
                                    scene.render.tolerance);
      view.settings = choice->settings;
    }
    frame = renderer_->render(view);
    scene.render = view.settings;
    scene_ = scene;
  }
  nb::dict stats = frame_stats(frame.stats, renderer_->devices());
  stats["settings"] = settings_dict(scene.render);
  if (choice) stats["tolerance"] = tolerance_stats(*choice);
  if (first_frame_) stats["startup_ms"] = startup_ms_;
  first_frame_ = false;
  stats["ert_error_bound"] = renderer_->ert_error_bound(scene.render);
  nb::dict result;
  result["eyes"] = eye_arrays(frame.eyes);
  result["stats"] = stats;
  result["background"] = background_of(scene);
  return result;
}

}  // namespace strata::python
