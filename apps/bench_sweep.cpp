// strata bench sweep: the driver. Registers the subcommand, runs the reference and the settings of
// each scene, and writes the outputs (bench_sweep_outputs.cpp, bench_sweep_plot.cpp).
#include "bench_sweep.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <tuple>

#include "commands.hpp"
#include "number_flags.hpp"
#include "output_files.hpp"
#include "render_report.hpp"
#include <strata/core/errors.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/render/tolerance.hpp>
#include <strata/render/views.hpp>
#include <strata/io/scene_file.hpp>

namespace strata::app::sweep {
namespace {

// Every combination of the axes' values, the last axis fastest.
std::vector<std::vector<double>> combinations(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<double>> all{{}};
  for (const SweepAxis& axis : axes) {
    std::vector<std::vector<double>> next;
    for (const std::vector<double>& prefix : all)
      for (double value : axis.values) {
        next.push_back(prefix);
        next.back().push_back(value);
      }
    all = std::move(next);
  }
  return all;
}

RenderSettings settings_of(const SweepScene& s, const Volume& volume, const std::vector<SweepAxis>& axes,
                           const std::vector<double>& values) {
  RenderSettings settings = s.scene.render;
  for (std::size_t a = 0; a < axes.size(); ++a) axes[a].apply(settings, volume, values[a]);
  return settings;
}

// One untimed frame first: the first dispatch of a pipeline pays for lazy set-up on some drivers.
Measurement measure(RayCaster& caster, const SweepScene& s, const CameraRays& rays, const RenderSettings& settings,
                    const std::vector<double>& values, int frames, const Image& reference) {
  Image image = caster.render(rays, s.scene.width, s.scene.height, settings);
  std::vector<double> ms;
  FrameTimings timings;
  for (int i = 0; i < frames; ++i) {
    image = caster.render(rays, s.scene.width, s.scene.height, settings, &timings);
    ms.push_back(timings.render_ms);
  }
  Measurement m{values, settings.step, settings.ert_transmittance};
  m.frame_ms = median(ms);
  m.frame_ms_min = *std::min_element(ms.begin(), ms.end());
  m.frame_ms_max = *std::max_element(ms.begin(), ms.end());
  m.samples = timings.samples;
  m.linear = linear_error(image, reference);
  m.srgb8 = srgb8_error(image, reference, settings.background);
  m.opaque_rgb_rmse = opaque_rgb_difference(image, reference).rmse;
  return m;
}

std::vector<double> tolerance_list(const SweepOptions& options) {
  std::vector<double> given;
  for (double tolerance : options.tolerances)
    if (tolerance > 0.0) given.push_back(tolerance);
  if (!options.tolerances.empty()) return given;
  return options.quick ? std::vector<double>{1e-2, 1e-3} : std::vector<double>{1e-2, 3e-3, 1e-3};
}

// The settings render/tolerance.hpp chooses for `tolerance` (its pilot timed apart), measured as the
// fixed settings are.
ToleranceMeasurement measure_tolerance(const vk::Instance& instance, RayCaster& caster, const SweepScene& s,
                                       const Volume& volume, const CameraRays& rays, const RenderSettings& model,
                                       double tolerance, int frames, const Image& reference) {
  ToleranceMeasurement t{tolerance};
  View view = view_of(s.scene);
  view.stereo = StereoSettings{};
  view.settings = model;
  try {
    ToleranceChoice choice = choose_for_tolerance(instance, volume, s.scene.transfer_function, view, tolerance);
    t.chosen = true;
    t.estimated_rmse = choice.estimated_rmse;
    t.choose_ms = choice.choose_ms;
    t.preintegration = choice.settings.preintegration;
    t.max_level = choice.settings.max_level;
    if (t.max_level > 0) caster.set_sample_levels(volume);  // the nested lattice's level grid, once
    t.measurement = measure(caster, s, rays, choice.settings, {}, frames, reference);
  } catch (const InputError& e) {
    t.why = e.what();
  }
  return t;
}

SceneResult sweep_scene(const vk::Instance& instance, vk::Device& device, const SweepScene& s,
                        const SweepOptions& options, int frames) {
  Volume volume = make_volume(s.scene);
  SceneResult result{s.name, s.file.string(), s.scene.width, s.scene.height,
                     std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z})};
  if (!options.quiet) std::cerr << "bench sweep: " << s.name << ", " << s.scene.width << "x" << s.scene.height << "\n";
  std::vector<SweepAxis> axes = sweep_axes(options);
  // One reference per combination of the axes that change the model, rendered when first needed.
  std::map<std::vector<double>, Image> references;
  auto reference_for = [&](const std::vector<double>& values) -> const Image& {
    SweepScene model = s;
    std::vector<double> key;
    for (std::size_t a = 0; a < axes.size(); ++a)
      if (axes[a].changes_reference) key.push_back(values[a]), axes[a].apply(model.scene.render, volume, values[a]);
    auto found = references.find(key);
    if (found != references.end()) return found->second;
    Image& reference = references[key] = cached_reference(model, volume, options.out, result);
    if (!options.quiet)
      std::cerr << "  reference: step " << result.reference_step << ", "
                << (result.reference_ms > 0 ? std::to_string(int(result.reference_ms)) + " ms" : "from the cache") << "\n";
    return reference;
  };
  std::vector<std::vector<double>> settings = combinations(axes);
  RayCaster caster(device, volume, s.scene.transfer_function);  // compiles the pipeline, outside the timings
  CameraRays rays = camera_rays(s.scene.camera, s.scene.width, s.scene.height);
  Progress progress("  settings", int(settings.size()), options.quiet);
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const Image& reference = reference_for(settings[i]);
    result.measurements.push_back(
        measure(caster, s, rays, settings_of(s, volume, axes, settings[i]), settings[i], frames, reference));
    const Measurement& m = result.measurements.back();
    progress.update(int(i + 1), std::to_string(int(m.frame_ms)) + " ms, rmse " + std::to_string(m.linear.rmse));
  }
  // The tolerance series renders the model of the first combination (the axes that change the model at
  // their first values), against its reference, with the scene's skipping (lossless: the sweep's first
  // value, off, would only slow it down).
  RenderSettings model = settings_of(s, volume, axes, settings.front());
  model.skipping = s.scene.render.skipping;
  for (double tolerance : tolerance_list(options))
    result.tolerance_series.push_back(
        measure_tolerance(instance, caster, s, volume, rays, model, tolerance, frames, reference_for(settings.front())));
  return result;
}

int run_sweep(SweepOptions options) {
  int frames = options.frames;
  SweepResults results{"", options.quick, frames};
  for (const SweepAxis& axis : sweep_axes(options)) results.axes.push_back(axis.name);
  std::vector<SweepScene> scenes = resolve_scenes(options, results.skipped);
  for (const auto& [name, why] : results.skipped) std::cerr << "bench sweep: skipping " << name << ": " << why << "\n";
  // The four files appear together or not at all (output_files.hpp); checked before the long sweep.
  const char* const files[] = {"results.csv", "results.json", "time_vs_error.svg", "summary.md"};
  for (const char* file : files) OutputSet::check_target("--out", options.out / file);
  vk::Instance instance;
  vk::Device device(instance, 0);
  results.device = device.name();
  for (const SweepScene& s : scenes) results.scenes.push_back(sweep_scene(instance, device, s, options, frames));
  OutputSet outputs;
  outputs.write(options.out / files[0], [&](const std::filesystem::path& f) { write_results_csv(results, f); });
  outputs.write(options.out / files[1], [&](const std::filesystem::path& f) { write_results_json(results, f); });
  outputs.write(options.out / files[2], [&](const std::filesystem::path& f) { write_plot_svg(results, f); });
  outputs.write(options.out / files[3], [&](const std::filesystem::path& f) { write_summary(results, f); });
  outputs.commit();
  if (!options.quiet)
    std::cout << "wrote results.csv, results.json, time_vs_error.svg and summary.md in " << options.out.string() << "\n";
  return validation_exit_code(instance);
}

}  // namespace

std::vector<SweepAxis> sweep_axes(const SweepOptions& options) {
  std::vector<double> steps = options.steps;
  if (steps.empty()) steps = {0.25, 0.5, 1, 2, 4};
  if (options.steps.empty() && options.quick) steps.pop_back();
  std::vector<double> ert = options.ert.empty() ? std::vector<double>{0.0, 1e-3, 1e-2} : options.ert;
  auto or_default = [](const std::vector<double>& given, std::vector<double> fallback) {
    return given.empty() ? fallback : given;
  };
  return {
      {"step_voxels", steps,
       [](RenderSettings& s, const Volume& v, double x) {
         s.step = x * std::min({v.spacing.x, v.spacing.y, v.spacing.z});
       }},
      {"ert_transmittance", ert, [](RenderSettings& s, const Volume&, double x) { s.ert_transmittance = x; }},
      // Lossless: the error columns of 0 and 1 agree exactly; the frame times show the speed-up.
      {"skipping", or_default(options.skipping, {0, 1}),
       [](RenderSettings& s, const Volume&, double x) { s.skipping = x != 0.0; }},
      // On (--shading 0,1) with the scene's lighting or the default coefficients, each value against
      // its own reference. Default off: it is a model, not an accuracy setting.
      {"shading", or_default(options.shading, {0}),
       [](RenderSettings& s, const Volume&, double x) { s.shading = x != 0.0; }, true},
      {"preintegration", or_default(options.preintegration, {0, 1}),
       [](RenderSettings& s, const Volume&, double x) { s.preintegration = x != 0.0; }},
      // 0 linear, 1 cubic. The B-spline smooths the data, so each filter is compared with a reference
      // that filters the same way: the error is the integration's, not the filter's (docs/optics.md
      // compares the filters with the continuous signal).
      {"filter", or_default(options.filter, {0}),
       [](RenderSettings& s, const Volume&, double x) { s.filter = x != 0.0 ? Filter::cubic : Filter::linear; }, true},
  };
}

}  // namespace strata::app::sweep

namespace strata::app {

// Registered by add_bench_command (bench_command.cpp) as `bench sweep`.
Command add_bench_sweep(CLI::App& bench) {
  auto options = std::make_shared<sweep::SweepOptions>();
  CLI::App* sub = bench.add_subcommand(
      "sweep", "Frame time against error for step size and early termination on the standard scenes");
  sub->add_option("--scenes", options->scenes,
                  "Scene files or standard names (ml256, sparse, tf-bands, ct-head), comma-separated; "
                  "default: all standard scenes")
      ->delimiter(',');
  sub->add_option("--out", options->out, "Folder for results.csv, results.json, time_vs_error.svg, summary.md");
  sub->add_flag("--quick", options->quick,
                "128-pixel images, steps of 1/4 to 2 voxels (instead of the scenes' sizes, 1/4 to 4)");
  sub->add_option("--frames", options->frames, "Timed frames per setting (the median is reported)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--size", options->size, "Image width in pixels (height keeps the aspect)")
      ->check(CLI::Range(1, 16384));
  sub->add_option("--steps", options->steps, "Steps in voxels, comma-separated")
      ->delimiter(',')
      ->check(finite_positive());
  sub->add_option("--ert", options->ert, "Early-termination transmittances, comma-separated (0: off)")
      ->delimiter(',')
      ->check(finite_in(0.0, 1.0, true));
  for (auto [flag, values, what] : {std::tuple{"--skipping", &options->skipping, "Empty-space skipping"},
                                    std::tuple{"--shading", &options->shading, "Gradient shading"},
                                    std::tuple{"--preintegration", &options->preintegration, "Pre-integration"},
                                    std::tuple{"--filter", &options->filter, "Filter (0 linear, 1 cubic)"}})
    sub->add_option(flag, *values, std::string(what) + " values, comma-separated 0 and 1 (default: see docs/accuracy.md)")
        ->delimiter(',')
        ->check(CLI::IsMember({0.0, 1.0}));
  sub->add_option("--tolerances", options->tolerances,
                  "The tolerance series: RMSE budgets, comma-separated, each rendered with the settings "
                  "--tolerance would choose (default 1e-2,3e-3,1e-3; --quick 1e-2,1e-3; 0: none)")
      ->delimiter(',')
      ->check(finite_in(0.0, 1.0));
  sub->add_flag("--quiet", options->quiet, "No progress, only notes about skipped scenes and errors");
  return {sub, [options] { return sweep::run_sweep(*options); }};
}

}  // namespace strata::app
