// strata render: one scene, on the GPU ray caster or the CPU reference, to EXR and PNG files.
#include <chrono>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "reference_renderer.hpp"
#include "render_report.hpp"
#include "scene.hpp"
#include "sort_last_render.hpp"

namespace strata::app {
namespace {

struct RenderOptions {
  std::string scene;
  std::vector<std::string> outputs;
  std::optional<int> width, height;
  std::optional<double> step, ert_transmittance;
  int frames = 1;
  std::string stats;
  bool reference = false;
  bool quiet = false;
  SortLastOptions sort_last;
  std::string composite = "cpu";
};

Scene prepared_scene(const RenderOptions& options) {
  Scene scene = options.scene.empty() ? default_scene() : load_scene_file(options.scene);
  if (options.width) scene.width = *options.width;
  if (options.height) scene.height = *options.height;
  if (options.step) scene.render.step = *options.step;
  if (options.ert_transmittance) scene.render.ert_transmittance = *options.ert_transmittance;
  return scene;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Image render_on_reference(const Scene& scene, const Volume& volume, const CameraRays& rays, RenderReport& report,
                          const RenderOptions& options) {
  RenderSettings settings = converged_settings(volume, scene.render);
  report.renderer = "reference";
  report.device = "CPU, double precision";
  report.step = settings.step;
  Image image;
  Progress progress("reference frame", options.frames, options.quiet);
  for (int i = 0; i < options.frames; ++i) {
    ReferenceStats stats;
    image = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, settings, &stats);
    report.frames.push_back({stats.render_ms, 0.0, stats.samples});
    progress.update(i + 1, std::to_string(int(stats.render_ms)) + " ms");
  }
  return image;
}

int run_render(const RenderOptions& options) {
  check_output_paths(options.outputs);
  Scene scene = prepared_scene(options);
  auto start = std::chrono::steady_clock::now();
  Volume volume = make_volume(scene);
  if (!options.quiet)
    for (const std::string& warning : volume.warnings) std::cerr << "strata: warning: " << warning << "\n";
  if (!options.quiet)
    std::cerr << "strata: volume " << volume.dims.x << "x" << volume.dims.y << "x" << volume.dims.z << " "
              << to_string(volume.type) << " ready in " << int(ms_since(start)) << " ms\n";
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  RenderReport report;
  report.width = scene.width;
  report.height = scene.height;

  std::optional<vk::Instance> instance;
  Image image;
  if (options.reference) {
    image = render_on_reference(scene, volume, rays, report, options);
  } else {
    instance.emplace();
    SortLastOptions sort_last = options.sort_last;
    sort_last.frames = options.frames;
    sort_last.quiet = options.quiet;
    sort_last.composite = options.composite == "gpu" ? CompositePath::gpu : CompositePath::cpu;
    image = render_sort_last(scene, volume, *instance, sort_last, report);
  }
  write_outputs(image, scene.render.background, options.outputs);
  if (!options.stats.empty()) write_stats_json(report, options.stats);
  if (!options.quiet) {
    std::cout << summary_line(report) << "\n";
    if (report.startup_ms > 0) std::cout << "start-up (upload, pipeline): " << int(report.startup_ms) << " ms\n";
    for (const std::string& out : options.outputs) std::cout << "wrote " << out << "\n";
  }
  return instance ? validation_exit_code(*instance) : 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "Render a scene to image files");
  sub->add_option("--scene", options->scene, "Scene file (JSON); without it, the built-in default scene")
      ->check(CLI::ExistingFile);
  sub->add_option("--out", options->outputs, "Output image, .exr (linear, premultiplied) or .png (sRGB); repeatable");
  sub->add_option("--width", options->width, "Image width in pixels")->check(CLI::Range(1, 16384));
  sub->add_option("--height", options->height, "Image height in pixels")->check(CLI::Range(1, 16384));
  sub->add_option("--step", options->step, "Distance between samples along a ray, world units")
      ->check(CLI::PositiveNumber);
  sub->add_option("--ert-transmittance", options->ert_transmittance,
                  "Stop a ray once its transmittance is below this (0: never)")
      ->check(CLI::Range(0.0, 0.999999));
  sub->add_option("--frames", options->frames, "Render this many frames (for timing)")->check(CLI::Range(1, 100000));
  sub->add_option("--stats", options->stats, "Write timings and sample counts as JSON");
  sub->add_option("--devices", options->sort_last.devices,
                  "Logical devices (one per GPU, round-robin; several on one GPU if needed)")
      ->check(CLI::Range(1, 64));
  sub->add_option("--bricks-per-device", options->sort_last.bricks_per_device, "Bricks of the kd-tree per device")
      ->check(CLI::Range(1, 512));
  sub->add_option("--composite", options->composite,
                  "Where partial images are blended: cpu (threads on the host; fastest on lavapipe) or gpu "
                  "(a compute shader on the device that owns the final image)")
      ->check(CLI::IsMember({"cpu", "gpu"}));
  sub->add_option("--partials", options->sort_last.partials_dir,
                  "Also write each brick's partial image (EXR with metadata) into this folder");
  sub->add_flag("--reference", options->reference, "Render with the CPU double-precision reference (ground truth)");
  sub->add_flag("--quiet", options->quiet, "Print nothing but errors");
  return {sub, [options] { return run_render(*options); }};
}

}  // namespace strata::app
