// strata render: one scene, on the GPU ray caster or the CPU reference, to EXR and PNG files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "clipping_flags.hpp"
#include "cluster_render.hpp"
#include "commands.hpp"
#include "error_estimate.hpp"
#include "frame_plan.hpp"
#include "number_flags.hpp"
#include "output_files.hpp"
#include "path_render.hpp"
#include <strata/core/number_text.hpp>
#include <strata/render/preflight.hpp>
#include <strata/render/tolerance.hpp>
#include <strata/io/scene_overrides.hpp>
#include <strata/render/views.hpp>
#include <strata/reference/exact_reference.hpp>
#include <strata/reference/converged_reference.hpp>
#include <strata/reference/reference_renderer.hpp>
#include "render_report.hpp"
#include <strata/core/scene.hpp>
#include "sort_last_render.hpp"
#include "view_outputs.hpp"
#include <strata/io/volume_sequence.hpp>
#include <strata/io/scene_file.hpp>

namespace strata::app {
namespace {

struct RenderOptions {
  std::string scene;
  std::vector<std::string> outputs;
  std::optional<int> width, height;
  std::optional<double> step, ert_transmittance, tolerance, level_tolerance;
  std::optional<int> max_level;
  std::string frames = "1";  // a count, or "all" time steps
  std::string residency = "auto";
  std::string partition = "bricks";
  std::optional<int> device_memory_mb;
  std::string stats;
  bool reference = false;
  std::string reference_kind = "auto";  // auto (exact where supported), exact, or lattice
  bool error_estimate = false;
  bool quiet = false;
  SortLastOptions sort_last;
  std::string blend = "cpu";  // where one process blends its partials
  bool mpi = false;
  std::string composite = "auto";  // the strategy across MPI ranks
  int radix_k = 4;
  std::string stereo;
  std::optional<double> eye_separation, convergence;
  std::string skipping;  // on|off: overrides render.skipping
  std::string shading;   // on|off: overrides the scene's lighting (on without it: default coefficients)
  std::string preintegration;  // on|off: overrides render.preintegration
  std::string filter;          // linear|cubic: overrides render.filter
  std::string debug;           // bricks: each brick's partial tinted by its colour
  ClippingFlags clipping;
  std::string path;            // a camera path: a movie (path_render.hpp)
  bool frames_given = false;
};

std::optional<bool> on_off(const std::string& value) {
  if (value.empty()) return std::nullopt;
  return value == "on";
}

SceneOverrides scene_overrides(const RenderOptions& options) {
  SceneOverrides o;
  o.width = options.width;
  o.height = options.height;
  o.step = options.step;
  o.ert_transmittance = options.ert_transmittance;
  o.max_level = options.max_level;
  o.level_tolerance = options.level_tolerance;
  o.tolerance = options.tolerance;
  o.skipping = on_off(options.skipping);
  o.shading = on_off(options.shading);
  o.preintegration = on_off(options.preintegration);
  if (!options.filter.empty()) o.filter = options.filter == "cubic" ? Filter::cubic : Filter::linear;
  try {
    if (!options.stereo.empty()) o.stereo = parse_stereo_mode(options.stereo);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--stereo: ") + e.what());
  }
  o.eye_separation = options.eye_separation;
  o.convergence = options.convergence;
  return o;
}

Scene prepared_scene(const RenderOptions& options) {
  Scene scene = options.scene.empty() ? default_scene() : load_scene_file(options.scene);
  apply_overrides(scene, scene_overrides(options), OverrideStyle::flag);
  apply_clipping_flags(options.clipping, scene.render.clip);
  return scene;
}

// How messages name the prepared scene's settings: by the flag that overrode one, else the scene's key.
SettingNames setting_names(const RenderOptions& options) {
  SettingNames names = override_setting_names(options.scene, scene_overrides(options), OverrideStyle::flag);
  name_clipping_flags(options.clipping, names);
  return names;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Which reference --reference renders: the exact one where it models the scene's settings
// (exact_reference_supports), else the point-sampled one on its converged lattice. "lattice" keeps
// that point reference reachable where the exact one would serve too.
ReferenceKind reference_kind(const RenderOptions& options) {
  return parse_reference_kind(options.reference_kind, "--reference-kind");
}

bool use_exact_reference(const RenderOptions& options, const RenderSettings& settings) {
  const ReferenceKind kind = reference_kind(options);
  if (kind == ReferenceKind::lattice) return false;
  bool supported = exact_reference_supports(settings);
  if (kind == ReferenceKind::exact && !supported)
    throw InputError("--reference-kind exact: not supported with shading or the cubic filter (use lattice)");
  return supported;
}

// One eye of one frame on the chosen reference, its time and work into `record`, its bound into
// `report`.
Image render_reference_eye(const Volume& volume, const Scene& scene, const CameraRays& rays, ReferenceKind kind,
                           FrameRecord& record, RenderReport& report) {
  ConvergedReference result = render_converged_reference(volume, scene.transfer_function, rays, scene.width,
                                                         scene.height, scene.render, {}, kind);
  record.render_ms += result.render_ms;
  record.samples += result.work;
  report.reference_max_bound = std::max(report.reference_max_bound, result.max_bound);
  report.reference_rms_bound = std::max(report.reference_rms_bound, result.rms_bound);
  return std::move(result.image);
}

// Each frame's time step on the reference, in order; each eye's ground truth (one for mono).
RenderedViews render_on_reference(const Scene& scene, const VolumeSequence& sequence, const FramePlan& plan,
                                  const FrameSink& sink, RenderReport& report, const RenderOptions& options) {
  bool exact = use_exact_reference(options, scene.render);
  report.renderer = "reference";
  report.reference_kind = exact ? "exact" : "lattice";
  report.device = "CPU, double precision";
  report.step = exact ? 0.0 : converged_settings(sequence.description(), scene.render).step;
  std::vector<CameraRays> eyes;
  if (scene.stereo.mode == StereoMode::mono) {
    eyes.push_back(camera_rays(scene.camera, scene.width, scene.height));
  } else {
    StereoPair pair = stereo_pair(scene.camera, scene.width, scene.height, scene.stereo);
    eyes = {pair.left, pair.right};
  }
  RenderedViews views;
  views.eyes.resize(eyes.size());
  const int frames = int(plan.steps.size());
  Progress progress("reference frame", frames, options.quiet);
  for (int i = 0; i < frames; ++i) {
    FrameRecord record;
    record.step = plan.steps[std::size_t(i)];
    std::shared_ptr<const Volume> volume = sequence.load(record.step);
    for (std::size_t e = 0; e < eyes.size(); ++e)
      views.eyes[e] = render_reference_eye(*volume, scene, eyes[e], reference_kind(options), record, report);
    report.frames.push_back(record);
    sink(i, record.step, views);
    progress.update(i + 1, std::to_string(int(record.render_ms)) + " ms");
  }
  return views;
}

SortLastOptions sort_last_options(const RenderOptions& options, const FramePlan& plan) {
  SortLastOptions sort_last = options.sort_last;
  sort_last.frame_steps = plan.steps;
  sort_last.quiet = options.quiet;
  sort_last.composite = options.blend == "gpu" ? CompositePath::gpu : CompositePath::cpu;
  try {
    sort_last.residency = parse_residency(options.residency);
    sort_last.partition = parse_partition(options.partition);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--residency/--partition: ") + e.what());
  }
  if (options.device_memory_mb) sort_last.device_memory = std::uint64_t(*options.device_memory_mb) << 20;
  if (options.debug == "bricks") sort_last.debug = DebugImage::bricks;
  if (sort_last.partition == Partition::time && sort_last.bricks_per_device != 1)
    throw InputError("--partition time: each device renders whole time steps; --bricks-per-device must be 1");
  return sort_last;
}

// The --mpi path: what the cluster renderer needs of the options (the scene prepared per rank).
ClusterRenderRequest cluster_request(const RenderOptions& options) {
  if (options.blend != "cpu") throw InputError("--blend gpu: not supported with --mpi (ranks blend on the CPU)");
  if (!options.sort_last.partials_dir.empty()) throw InputError("--partials: not supported with --mpi");
  if (options.reference) throw InputError("--reference: not supported with --mpi");
  if (options.error_estimate) throw InputError("--error-estimate: not supported with --mpi");
  if (options.tolerance)
    throw InputError("--tolerance: not supported with --mpi yet (its pilot renders the whole volume on one device)");
  if (!options.debug.empty())
    throw InputError("--debug " + options.debug +
                     ": not supported with --mpi (ranks composite their layers among themselves)");
  SortLastOptions sort_last = sort_last_options(options, FramePlan{});
  ClusterRenderRequest request{options.outputs, options.stats, options.frames, options.quiet, options.sort_last.devices,
                               options.sort_last.bricks_per_device, options.composite, options.radix_k};
  request.residency = sort_last.residency;
  request.prefetch = sort_last.prefetch;
  request.partition = sort_last.partition;
  request.device_memory = sort_last.device_memory;
  request.prepare_scene = [&options] {
    Scene scene = prepared_scene(options);
    preflight_scene(scene, setting_names(options), nullptr, {});  // the devices are each rank's to judge
    return scene;
  };
  return request;
}

// The early-termination bound of the settings that ran, and with --error-estimate the step error of
// the first eye (for stereo: the left, whose rays camera_rays or stereo_pair made).
void report_error_bounds(const Scene& scene, const Volume& volume, const vk::Instance* instance,
                         const RenderedViews& views, const RenderOptions& options, RenderReport& report) {
  double ert = options.reference ? converged_settings(volume, scene.render).ert_transmittance
                                 : scene.render.ert_transmittance;
  // The exact reference's own bound already holds what its termination leaves out.
  report.ert_error_bound =
      report.reference_kind == "exact" ? 0.0 : ert_error_bound(scene.transfer_function, ert, report.bricks);
  if (!options.error_estimate) return;
  if (instance == nullptr) throw InputError("--error-estimate: not supported with --reference (it is converged)");
  CameraRays rays = scene.stereo.mode == StereoMode::mono
                        ? camera_rays(scene.camera, scene.width, scene.height)
                        : stereo_pair(scene.camera, scene.width, scene.height, scene.stereo).left;
  report.step_error = estimate_render_step_error(*instance, scene, volume, rays, views.eyes.front());
}

// Every path the run will write, checked before the volume loads (so a bad --stats path does not wait
// for the render); nothing is created.
void check_run_outputs(const RenderOptions& options, const Scene& scene) {
  check_output_paths(options.outputs, scene.stereo.mode);
  if (!options.stats.empty()) OutputSet::check_target("--stats", options.stats);
  if (!options.sort_last.partials_dir.empty())
    OutputSet::check_target("--partials", std::filesystem::path(options.sort_last.partials_dir) / "brick_0000.exr");
}

void print_written(const RenderReport& report, const std::vector<std::string>& written) {
  std::cout << summary_line(report) << "\n";
  if (report.startup_ms > 0) std::cout << "start-up (upload, pipeline): " << int(report.startup_ms) << " ms\n";
  if (written.size() > 4)
    std::cout << "wrote " << written.size() << " files, " << written.front() << " .. " << written.back() << "\n";
  else
    for (const std::string& out : written) std::cout << "wrote " << out << "\n";
}

// --debug tints the sort-last bricks: the reference has none, and the step-error estimate would
// compare the tinted image with a plain one.
void check_debug(const RenderOptions& options) {
  if (options.debug.empty()) return;
  if (options.reference)
    throw InputError("--debug " + options.debug + ": not supported with --reference (it renders no bricks)");
  if (options.error_estimate)
    throw InputError("--debug " + options.debug +
                     ": not supported with --error-estimate (the estimate needs the plain image)");
}

// render.tolerance: the settings chosen for the first frame's step take the scene's (time-varying
// volumes keep them for every step: the transfer function, and so the model, is the same).
void choose_settings(Scene& scene, const VolumeSequence& sequence, const FramePlan& plan, const vk::Instance& instance,
                     const RenderOptions& options, RenderReport& report) {
  if (!(scene.render.tolerance > 0.0)) return;
  View view = view_of(scene);
  view.step = plan.steps.front();
  // Two phases report: the pilot's reference rows, then its candidates.
  std::optional<Progress> progress;
  std::string phase;
  WorkControl control;
  control.progress = [&](const ProgressEvent& event) {
    if (event.what != phase) {
      progress.reset();
      progress.emplace(phase = event.what, event.total, options.quiet);
    }
    progress->update(event.done, "");
  };
  try {
    report.tolerance = choose_for_tolerance(instance, *sequence.load(view.step), scene.transfer_function, view,
                                            scene.render.tolerance, control);
  } catch (const InputError& e) {
    throw InputError(setting_names(options)("render.tolerance") + ": " + e.what());
  }
  scene.render = report.tolerance->settings;
  if (!options.quiet)
    std::cerr << "strata: tolerance " << number_text(scene.render.tolerance) << ": step "
              << number_text(scene.render.step) << ", ert " << number_text(scene.render.ert_transmittance)
              << (scene.render.preintegration ? ", pre-integrated" : "")
              << (scene.render.max_level > 0 ? ", adaptive to level " + std::to_string(scene.render.max_level) : "")
              << " (estimated RMSE "
              << number_text(report.tolerance->estimated_rmse) << ", " << report.tolerance->tried.size()
              << " pilot renders in " << int(report.tolerance->choose_ms) << " ms)\n";
}

// --path: a movie along a camera path. What renders one image from the scene's own camera (the
// references, partial files, the error estimate, the tolerance's pilot of that view, MPI) is refused.
// --stats reports the movie's frames.
PathRenderRequest path_request(const RenderOptions& options) {
  auto refuse = [](bool given, const std::string& flag) {
    if (given) throw InputError(flag + ": not supported with --path");
  };
  refuse(options.mpi, "--mpi");
  refuse(options.reference, "--reference");
  refuse(!options.sort_last.partials_dir.empty(), "--partials");
  refuse(options.error_estimate, "--error-estimate");
  refuse(options.tolerance.has_value(), "--tolerance");
  PathRenderRequest request;
  request.path_file = options.path;
  request.frames = options.frames;
  request.frames_given = options.frames_given;
  request.outputs = options.outputs;
  request.stats = options.stats;
  request.quiet = options.quiet;
  request.stereo = scene_overrides(options).stereo;
  request.eye_separation = options.eye_separation;
  request.convergence = options.convergence;
  request.sort_last = sort_last_options(options, FramePlan{});
  request.sort_last.quiet = options.quiet;
  request.prepare_scene = [&options] {
    Scene scene = prepared_scene(options);
    if (scene.render.tolerance > 0.0)
      throw InputError(setting_names(options)("render.tolerance") + ": not supported with --path");
    return scene;
  };
  request.names = setting_names(options);
  return request;
}

int run_render(const RenderOptions& options) {
  if (!options.path.empty()) return run_path_render(path_request(options));
  if (options.mpi) return run_cluster_render(cluster_request(options));
  check_debug(options);
  Scene scene = prepared_scene(options);
  check_run_outputs(options, scene);
  std::optional<vk::Instance> instance;
  if (!options.reference) instance.emplace();
  preflight_scene(scene, setting_names(options), instance ? &*instance : nullptr,
                  multi_device_options(sort_last_options(options, FramePlan{})));
  auto start = std::chrono::steady_clock::now();
  VolumeSequence sequence(scene);
  FramePlan plan = plan_frames(options.frames, sequence.steps(), options.outputs);
  if (sequence.steps() > 1 && plan.steps.size() > 1 && !options.sort_last.partials_dir.empty())
    throw InputError("--partials: needs a single time step (set volume.time_step in the scene)");
  const Volume& volume = sequence.description();
  if (!options.quiet)
    for (const std::string& warning : sequence.warnings()) std::cerr << "strata: warning: " << warning << "\n";
  if (!options.quiet)
    std::cerr << "strata: volume " << volume.dims.x << "x" << volume.dims.y << "x" << volume.dims.z << " "
              << to_string(volume.type)
              << (sequence.steps() > 1 ? ", " + std::to_string(sequence.steps()) + " time steps," : "")
              << " ready in " << int(ms_since(start)) << " ms\n";
  RenderReport report;
  report.width = scene.width;
  report.height = scene.height;

  // Every file of the run goes into one set, renamed into place only when all of them are written:
  // frames as they are done (each under its step number), partials, the last image, the stats.
  OutputSet outputs;
  std::vector<std::string> written;  // images, each once
  auto write_images = [&](const RenderedViews& views, int step) {
    for (const std::string& out : write_views(outputs, views, scene.stereo.mode, scene.render.background,
                                              frame_outputs(options.outputs, sequence.step_number(step))))
      if (std::find(written.begin(), written.end(), out) == written.end()) written.push_back(out);
  };
  FrameSink sink = [&](int, int step, const RenderedViews& frame_views) {
    if (plan.per_frame_outputs) write_images(frame_views, step);
  };
  if (!options.reference) choose_settings(scene, sequence, plan, *instance, options, report);
  RenderedViews views;
  if (options.reference) {
    views = render_on_reference(scene, sequence, plan, sink, report, options);
  } else {
    SortLastOptions sort_last = sort_last_options(options, plan);
    sort_last.outputs = &outputs;
    views = render_sort_last(scene, sequence, *instance, sort_last, sink, report);
  }
  report_error_bounds(scene, *sequence.load(plan.steps.back()), instance ? &*instance : nullptr, views, options,
                      report);
  if (!plan.per_frame_outputs) write_images(views, plan.steps.back());
  if (!options.stats.empty()) write_stats_json(outputs, report, options.stats);
  outputs.commit();
  if (!options.quiet) print_written(report, written);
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
      ->check(finite_positive());
  sub->add_option("--ert-transmittance", options->ert_transmittance,
                  "Stop a ray once its transmittance is below this (0: never)")
      ->check(finite_in(0.0, 1.0, true));
  sub->add_option("--max-level", options->max_level,
                  "Adaptive sampling: cells sample every 2^L-th point of the step's lattice, L up to this "
                  "(0: off; render.max_level)")
      ->check(CLI::Range(0, 3));
  sub->add_option("--level-tolerance", options->level_tolerance,
                  "Adaptive sampling's threshold: smaller keeps finer levels (render.level_tolerance)")
      ->check(finite_positive());
  sub->add_option("--skipping", options->skipping, "Empty-space skipping, lossless (default: the scene's, on)")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--preintegration", options->preintegration,
                  "Pre-integrated transfer function (default: the scene's render.preintegration, off)")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--filter", options->filter, "Voxel filter: linear, or cubic (tricubic B-spline; default: the scene's)")
      ->check(CLI::IsMember({"linear", "cubic"}));
  sub->add_option("--shading", options->shading, "Gradient shading (default: on when the scene has \"lighting\")")
      ->check(CLI::IsMember({"on", "off"}));
  add_clipping_flags(sub, options->clipping);
  CLI::Option* frames = sub->add_option("--frames", options->frames,
                  "Frames to render: a count (frame i shows time step i mod T; of a static volume, repeats for "
                  "timing) or 'all' (every time step once; --out then needs a pattern such as frames/%04d.exr)");
  sub->add_option("--path", options->path,
                  "A camera path (JSON, as strata view --record writes): render --frames N along it, into --out "
                  "movie/%04d.png (docs/scene.md#camera-paths)");
  sub->add_option("--residency", options->residency,
                  "Where a time-varying volume's steps live: auto (cache if they fit), cache (all resident), "
                  "stream (upload, then render), async (upload the next steps while one renders)")
      ->check(CLI::IsMember({"auto", "cache", "stream", "async"}));
  sub->add_option("--prefetch", options->sort_last.prefetch, "async: time steps uploaded ahead of the one rendering")
      ->check(CLI::Range(1, 64));
  sub->add_option("--partition", options->partition,
                  "How devices share the work: bricks (each step split across devices) or time (each device "
                  "renders a contiguous range of time steps)")
      ->check(CLI::IsMember({"bricks", "time"}));
  sub->add_option("--device-memory", options->device_memory_mb,
                  "Budget for volume data per device, MiB (default: the device's memory)")
      ->check(CLI::Range(1, 16 << 20));
  sub->add_option("--stats", options->stats, "Write timings and sample counts as JSON");
  sub->add_option("--devices", options->sort_last.devices,
                  "Logical devices (one per GPU, round-robin; several on one GPU if needed)")
      ->check(CLI::Range(1, 64));
  sub->add_option("--bricks-per-device", options->sort_last.bricks_per_device, "Bricks of the kd-tree per device")
      ->check(CLI::Range(1, 512));
  sub->add_option("--blend", options->blend,
                  "Where partial images are blended: cpu (threads on the host; fastest on lavapipe) or gpu "
                  "(a compute shader on the device that owns the final image)")
      ->check(CLI::IsMember({"cpu", "gpu"}));
  sub->add_option("--partials", options->sort_last.partials_dir,
                  "Also write each brick's partial image (EXR with metadata) into this folder");
  sub->add_option("--debug", options->debug,
                  "A debug image instead of the plain one: bricks (each brick's partial tinted by a colour of its "
                  "own before compositing, to show the kd partition over --devices)")
      ->check(CLI::IsMember({"bricks"}));
  sub->add_option("--stereo", options->stereo,
                  "Stereo output: mono, separate (x_left, x_right), side-by-side, top-bottom, anaglyph, multiview "
                  "(one EXR with views left and right)")
      ->check(CLI::IsMember({"mono", "separate", "side-by-side", "top-bottom", "anaglyph", "multiview"}));
  sub->add_option("--eye-separation", options->eye_separation,
                  "Distance between the eyes, world units (default: convergence / 30)")
      ->check(finite_non_negative());
  sub->add_option("--convergence", options->convergence,
                  "Distance to the zero-parallax plane (default: eye to target)")
      ->check(finite_positive());
  sub->add_flag("--reference", options->reference, "Render with the CPU double-precision reference (ground truth)");
  sub->add_option("--reference-kind", options->reference_kind,
                  "auto: the exact reference where it applies (no shading, linear filter), else lattice; exact; "
                  "or lattice (point-sampled at 1/8 voxel)")
      ->check(CLI::IsMember({"auto", "exact", "lattice"}));
  sub->add_flag("--error-estimate", options->error_estimate,
                "Estimate the step-size error for --stats: a centred tile rendered again at half the step")
      ->excludes("--reference");
  sub->add_option("--tolerance", options->tolerance,
                  "Choose the step, termination and pre-integration for an RMSE of at most this against the "
                  "converged reference, at the least cost (render.tolerance)")
      ->check(finite_positive())
      ->excludes("--step")
      ->excludes("--ert-transmittance")
      ->excludes("--preintegration")
      ->excludes("--max-level")
      ->excludes("--level-tolerance")
      ->excludes("--reference");
  sub->add_flag("--quiet", options->quiet, "Print nothing but errors");
  sub->add_flag("--mpi", options->mpi,
                "Render as one rank of an MPI job (mpirun -np R strata render --mpi ...): --devices per rank, "
                "one kd-tree over all ranks, the image on rank 0 (docs/cluster.md)");
  sub->add_option("--composite", options->composite,
                  "Compositing across MPI ranks: direct, binary-swap, radix-k, tree, or auto (time each on the first "
                  "frame, keep the fastest)")
      ->check(CLI::IsMember({"direct", "binary-swap", "radix-k", "tree", "auto"}));
  sub->add_option("--radix-k", options->radix_k, "Group size of radix-k compositing")->check(CLI::Range(2, 1024));
  return {sub, [options, frames] {
            options->frames_given = frames->count() > 0;
            return run_render(*options);
          }};
}

}  // namespace strata::app
