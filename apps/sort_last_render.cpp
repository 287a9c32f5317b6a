#include "sort_last_render.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "fault_injection.hpp"
#include <strata/render/multi_device_renderer.hpp>
#include <strata/io/partial_files.hpp>
#include <strata/partition/visibility_order.hpp>
#include <strata/render/renderer.hpp>

namespace strata::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Into the run's output set: the folder is made when the first file is written, and nothing stays if
// the run fails later. `render` is this run's id; `suffix` names the view ("" mono, "_left", "_right").
void write_partials(OutputSet& outputs, const MultiDeviceRenderer& renderer, const std::vector<PartialImage>& partials,
                    const Scene& scene, const Volume& volume, const std::string& folder, const std::string& render,
                    const std::string& suffix) {
  std::vector<KdPath> paths = kd_paths(renderer.partition(), volume);
  PartialSet set{render, suffix.empty() ? "" : suffix.substr(1), int(paths.size()), {}};
  for (const PartialImage& partial : partials)
    if (!partial.rect.empty()) set.written.push_back(partial.brick);
  for (const PartialImage& partial : partials) {
    if (partial.rect.empty()) continue;
    PartialMetadata metadata;
    metadata.set = set;
    std::tie(metadata.brick_lo, metadata.brick_hi) = renderer.partition().world_bounds(partial.brick, volume);
    metadata.image_width = scene.width;
    metadata.image_height = scene.height;
    metadata.kd_path = paths[std::size_t(partial.brick)];
    metadata.camera = scene.camera;
    metadata.background = scene.render.background;
    char name[48];
    std::snprintf(name, sizeof(name), "brick_%04d%s.exr", partial.brick, suffix.c_str());
    outputs.write(std::filesystem::path(folder) / name,
                  [&](const std::filesystem::path& file) { write_partial_exr(partial, metadata, file); });
  }
}

}  // namespace

void describe_renderer(const MultiDeviceRenderer& renderer, const Scene& scene, const SortLastOptions& options,
                       RenderReport& report) {
  report.renderer = "gpu";
  report.device = renderer.device_name();
  report.devices = options.devices;
  report.step = scene.render.step;
  report.bricks = int(renderer.partition().bricks().size());
  report.empty_bricks = renderer.empty_bricks();
  report.uploads = renderer.uploads();
  report.time_steps = renderer.steps();
  report.residency = to_string(renderer.residency().mode);
  report.slots_per_brick = renderer.residency().slots;
  report.partition = to_string(renderer.partition_mode());
  report.transfer_queues = renderer.transfer_queue_descriptions();
  report.device_budget = renderer.device_budget();
  report.device_memory = renderer.device_memory();
  if (!options.quiet)
    for (const std::string& note : renderer.notes()) std::cerr << "strata: " << note << "\n";
}

RendererOptions renderer_options(const SortLastOptions& options) {
  RendererOptions renderer;
  renderer.devices = options.devices;
  renderer.bricks_per_device = options.bricks_per_device;
  renderer.fault = fault_from_environment();
  renderer.residency = options.residency;
  renderer.prefetch = options.prefetch;
  renderer.partition = options.partition;
  renderer.device_memory = options.device_memory;
  renderer.blend = options.composite == CompositePath::gpu ? Blend::gpu : Blend::cpu;
  renderer.keep_partials = !options.partials_dir.empty();
  renderer.tint_bricks = options.debug == DebugImage::bricks;
  return renderer;
}

MultiDeviceOptions multi_device_options(const SortLastOptions& options) {
  return strata::multi_device_options(renderer_options(options));
}

RenderedViews render_sort_last(const Scene& scene, const VolumeSequence& sequence, const vk::Instance& instance,
                               const SortLastOptions& options, const FrameSink& sink, RenderReport& report) {
  if (!options.partials_dir.empty() && options.outputs == nullptr)
    throw std::logic_error("render_sort_last: --partials needs an output set");
  auto start = std::chrono::steady_clock::now();
  RendererOptions renderer_settings = renderer_options(options);
  renderer_settings.settings = scene.render;
  Renderer renderer(instance, sequence, scene.transfer_function, renderer_settings);
  report.startup_ms = ms_since(start);
  describe_renderer(renderer.devices(), scene, options, report);
  const View view = view_of(scene);
  int dispatches_before = renderer.devices().dispatches();
  RenderedViews images;
  const int frames = int(options.frame_steps.size());
  Progress progress(frames > 1 && sequence.steps() > 1 ? "time step" : "frame", frames, options.quiet);
  int completed = 0;
  const std::string render_id = options.partials_dir.empty() ? "" : new_render_id();
  renderer.render_steps(options.frame_steps, view, [&](Frame& frame) {
    const FrameStats& stats = frame.stats;
    report.frames.push_back({stats.render_ms, stats.readback_ms, stats.composite_ms, stats.samples,
                             stats.upload_wait_ms, double(stats.uploaded_bytes), frame.step});
    for (const std::string& event : stats.events) {
      report.events.push_back(event);
      if (!options.quiet) std::cerr << "strata: " << event << "\n";
    }
    if (frame.index + 1 == frames && !options.partials_dir.empty()) {
      const std::vector<EyeView> eyes = eye_views(view);
      for (std::size_t eye = 0; eye < eyes.size(); ++eye) {
        Scene eye_scene = scene;
        eye_scene.camera = eyes[eye].camera;
        write_partials(*options.outputs, renderer.devices(), frame.partials[eye], eye_scene, renderer.volume(),
                       options.partials_dir, render_id, eyes[eye].suffix);
      }
    }
    if (sink) {  // the frame's own images, lent and taken back: the next frame reuses their pages
      RenderedViews shown;
      shown.eyes.swap(frame.eyes);
      sink(frame.index, frame.step, shown);
      shown.eyes.swap(frame.eyes);
    }
    if (++completed == frames) images.eyes = frame.eyes;
    progress.update(completed, std::to_string(int(report.frames.back().frame_ms())) + " ms");
  });
  report.dispatches = renderer.devices().dispatches() - dispatches_before;
  report.uploads = renderer.devices().uploads();  // bricks moved to surviving devices upload again
  report.devices_lost = renderer.devices().devices_lost();
  report.device_memory = renderer.devices().device_memory();  // the peaks include every frame's outputs
  return images;
}

}  // namespace strata::app
