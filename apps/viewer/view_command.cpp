// strata view: the interactive viewer (docs/viewer.md). A GLFW window presenting through a Vulkan
// swapchain, rendering with the same devices and compositor as `strata render`.
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "fault_injection.hpp"
#include <strata/io/image_files.hpp>
#include "number_flags.hpp"
#include "output_files.hpp"
#include <strata/core/number_text.hpp>
#include <strata/render/preflight.hpp>
#include <strata/render/tolerance.hpp>
#include <strata/render/views.hpp>
#include <strata/core/scene.hpp>
#include "viewer/display_pixels.hpp"
#include "viewer/frame_loop.hpp"
#include "viewer/overlay.hpp"
#include "viewer/path_recorder.hpp"
#include <strata/io/volume_sequence.hpp>
#include <strata/vk/device.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/io/scene_overrides.hpp>
#include "clipping_flags.hpp"

namespace strata::app {
namespace {

struct ViewOptions {
  std::string scene;
  std::optional<int> width, height;
  std::optional<double> step;
  int devices = 1;
  int bricks_per_device = 1;
  int frames = 0;
  std::string screenshot;
  std::string stereo = "mono";
  std::optional<double> eye_separation, convergence;
  bool orbit = false;
  bool play = false;
  bool quiet = false;
  ClippingFlags clipping;
  std::string record;  // K appends the view to this camera path file
  std::string overlay = "auto";  // shown at the start: auto is on, but off for --frames and --screenshot
};

// Tests and benchmarks (--frames, --screenshot) see the volume alone unless they ask, so their
// pixels and timings are those of a viewer without an overlay.
bool overlay_shown_at_start(const ViewOptions& options) {
  if (options.overlay != "auto") return options.overlay == "on";
  return options.frames == 0 && options.screenshot.empty();
}

SceneOverrides scene_overrides(const ViewOptions& options) {
  SceneOverrides o;
  o.width = options.width;
  o.height = options.height;
  o.step = options.step;
  o.stereo = parse_stereo_mode(options.stereo);
  o.eye_separation = options.eye_separation;
  o.convergence = options.convergence;
  return o;
}

Scene prepared_scene(const ViewOptions& options) {
  Scene scene = options.scene.empty() ? default_scene() : load_scene_file(options.scene);
  apply_overrides(scene, scene_overrides(options), OverrideStyle::flag);
  apply_clipping_flags(options.clipping, scene.render.clip);
  if (options.orbit && options.frames == 0) throw InputError("--orbit: needs --frames N");
  return scene;
}

// Which flag set a checked value, so that a message names it rather than the scene key.
SettingNames setting_names(const ViewOptions& options) {
  SettingNames names = override_setting_names(options.scene, scene_overrides(options), OverrideStyle::flag);
  name_clipping_flags(options.clipping, names);
  return names;
}

void report(const viewer::FrameTimer& timer, const viewer::Presenter& presenter, const ViewOptions& options) {
  if (options.quiet || options.frames == 0) return;
  const VkExtent2D extent = presenter.extent();
  std::cout << "view: " << timer.frames() << " frames at " << extent.width << "x" << extent.height
            << (options.orbit ? ", orbiting (half resolution while moving)" : ", still") << ": "
            << timer.fps_after_first() << " fps after the first frame\n";
}

// render.tolerance: the settings chosen once, for the scene's own view of its first step; orbiting
// keeps them (the distance to the volume, and so the error, changes little).
RenderSettings chosen_settings(const vk::Instance& instance, const Scene& scene, const VolumeSequence& sequence,
                               const ViewOptions& options) {
  try {
    ToleranceChoice choice =
        choose_for_tolerance(instance, *sequence.load(0), scene.transfer_function, view_of(scene), scene.render.tolerance);
    if (!options.quiet)
      std::cerr << "strata: tolerance " << number_text(choice.tolerance) << ": step " << number_text(choice.settings.step)
                << ", ert " << number_text(choice.settings.ert_transmittance)
                << (choice.settings.preintegration ? ", pre-integrated" : "")
                << (choice.settings.max_level > 0 ? ", adaptive to level " + std::to_string(choice.settings.max_level) : "")
                << " (estimated RMSE "
                << number_text(choice.estimated_rmse) << ")\n";
    return choice.settings;
  } catch (const InputError& e) {
    throw InputError(setting_names(options)("render.tolerance") + ": " + e.what());
  }
}

// Everything that lives between the instance and the window: the surface, the presenting device,
// the renderer and the loop. Returns once the loop is done; the screenshot is written before.
// K's keyframes into --record's file, each announced on stdout.
std::function<void(const Keyframe&)> keyframe_recorder(viewer::PathRecorder* recorder, const ViewOptions& options) {
  if (recorder == nullptr) return {};
  return [recorder, &options](const Keyframe& key) {
    recorder->add(key);
    if (!options.quiet) std::cout << "recorded keyframe " << recorder->keyframes() << " in " << options.record << "\n";
  };
}

void view_in(viewer::Window& window, const vk::Instance& instance, Scene scene, const ViewOptions& options,
             viewer::PathRecorder* recorder) {
  preflight_scene(scene, setting_names(options), &instance, {options.devices, options.bricks_per_device});
  VolumeSequence sequence(scene);
  if (scene.render.tolerance > 0.0) scene.render = chosen_settings(instance, scene, sequence, options);
  vk::Surface surface = window.create_surface(instance);
  vk::Device device(instance, 0, {VK_KHR_SWAPCHAIN_EXTENSION_NAME});
  viewer::Presenter presenter(device, surface.get(), window.framebuffer_size());
  RendererOptions devices;
  devices.devices = options.devices;
  devices.adopted_devices = {&device};  // device 0 renders where the frame is presented
  devices.bricks_per_device = options.bricks_per_device;
  devices.fault = fault_from_environment();
  viewer::ViewRenderer renderer(instance, scene, sequence, devices);
  viewer::LoopOptions loop{options.frames, options.orbit, !options.screenshot.empty(), options.play,
                          keyframe_recorder(recorder, options)};
  // Where the swapchain's images cannot be drawn into, there is no overlay (O does nothing).
  std::optional<viewer::Overlay> overlay;
  if (presenter.swapchain().color_attachment())
    overlay.emplace(window, instance, device, presenter, overlay_shown_at_start(options));
  viewer::FrameLoop frames(window, presenter, renderer, scene, scene.stereo.mode, loop,
                           overlay ? &*overlay : nullptr);
  const viewer::FrameTimer& timer = frames.run();
  report(timer, presenter, options);
  if (options.screenshot.empty()) return;
  const viewer::Screenshot& shot = presenter.screenshot();
  const Image image = viewer::decode_display_pixels(shot.pixels.data(), shot.order, shot.width, shot.height);
  write_output_file(options.screenshot, [&](const std::filesystem::path& file) { write_png(image, glm::dvec4(0.0), file); });
  if (!options.quiet) std::cout << "wrote " << options.screenshot << "\n";
}

int run_view(const ViewOptions& options) {
  Scene scene = prepared_scene(options);
  if (!options.screenshot.empty() && std::filesystem::path(options.screenshot).extension() != ".png")
    throw InputError("--screenshot " + options.screenshot + ": the screenshot is a PNG; use a .png name");
  if (!options.screenshot.empty()) OutputSet::check_target("--screenshot", options.screenshot);
  std::optional<viewer::PathRecorder> recorder;
  if (!options.record.empty()) recorder.emplace(options.record);
  viewer::Window window(scene.width, scene.height, "strata view");
  vk::Instance instance({.extensions = viewer::Window::required_instance_extensions()});
  view_in(window, instance, scene, options, recorder ? &*recorder : nullptr);
  return validation_exit_code(instance);  // after every Vulkan object but the instance is gone
}

}  // namespace

Command add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand("view", "Interactive viewer: a window, mouse orbit, zoom and pan (docs/viewer.md)");
  sub->add_option("--scene", options->scene, "Scene file (JSON); without it, the built-in default scene")
      ->check(CLI::ExistingFile);
  sub->add_option("--width", options->width, "Window width in pixels")->check(CLI::Range(1, 16384));
  sub->add_option("--height", options->height, "Window height in pixels")->check(CLI::Range(1, 16384));
  sub->add_option("--step", options->step, "Distance between samples along a ray, world units")
      ->check(finite_positive());
  sub->add_option("--devices", options->devices, "Logical devices, as for strata render")->check(CLI::Range(1, 64));
  sub->add_option("--bricks-per-device", options->bricks_per_device, "Bricks of the kd-tree per device")
      ->check(CLI::Range(1, 512));
  sub->add_option("--frames", options->frames, "Draw this many frames, then quit (tests, benchmarks)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--screenshot", options->screenshot, "Save the last presented image (PNG): the last of --frames N, or the one shown when the window closes");
  sub->add_option("--stereo", options->stereo, "Start in this stereo mode (the S key cycles them)")
      ->check(CLI::IsMember({"mono", "side-by-side", "anaglyph"}));
  sub->add_option("--eye-separation", options->eye_separation, "Distance between the eyes, world units")
      ->check(finite_non_negative());
  sub->add_option("--convergence", options->convergence, "Distance to the zero-parallax plane")
      ->check(finite_positive());
  add_clipping_flags(sub, options->clipping);
  sub->add_option("--record", options->record,
                  "K appends the camera (and stereo settings) to this camera path file, for strata render --path");
  sub->add_option("--overlay", options->overlay,
                  "Show the overlay (stats, window/level, stereo) at the start: auto shows it unless --frames or "
                  "--screenshot is given; O shows and hides it")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  sub->add_flag("--orbit", options->orbit, "With --frames: turn the camera 2 degrees a frame (the benchmark)");
  sub->add_flag("--play", options->play, "Start playing a time-varying scene (one time step a frame; space pauses)");
  sub->add_flag("--quiet", options->quiet, "Print nothing but errors");
  return {sub, [options] { return run_view(*options); }};
}

}  // namespace strata::app
