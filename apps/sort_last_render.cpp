#include "sort_last_render.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <strata/composite/composite.hpp>
#include "eye_views.hpp"
#include <strata/render/gpu_compositor.hpp>
#include "fault_injection.hpp"
#include <strata/render/multi_device_renderer.hpp>
#include <strata/io/partial_files.hpp>
#include <strata/partition/visibility_order.hpp>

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

namespace {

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
  if (!options.quiet)
    for (const std::string& note : renderer.notes()) std::cerr << "strata: " << note << "\n";
}

}  // namespace

MultiDeviceOptions multi_device_options(const SortLastOptions& options) {
  MultiDeviceOptions devices{options.devices, options.bricks_per_device, fault_from_environment()};
  devices.residency = options.residency;
  devices.prefetch = options.prefetch;
  devices.partition = options.partition;
  devices.device_memory = options.device_memory;
  return devices;
}

RenderedViews render_sort_last(const Scene& scene, const VolumeSequence& sequence, const vk::Instance& instance,
                               const SortLastOptions& options, const FrameSink& sink, RenderReport& report) {
  if (!options.partials_dir.empty() && options.outputs == nullptr)
    throw std::logic_error("render_sort_last: --partials needs an output set");
  auto start = std::chrono::steady_clock::now();
  MultiDeviceOptions devices = multi_device_options(options);
  devices.reach = sample_reach(scene.render, sequence.description().spacing);
  MultiDeviceRenderer renderer(instance, sequence, scene.transfer_function, devices);
  report.startup_ms = ms_since(start);
  describe_renderer(renderer, scene, options, report);
  const Volume& volume = sequence.description();

  std::vector<EyeView> views = eye_views(scene);
  std::vector<CameraRays> rays;
  std::vector<std::vector<int>> orders;  // per eye: with a split plane between the eyes they differ
  for (const EyeView& view : views) {
    rays.push_back(view.rays);
    orders.push_back(visibility_order(renderer.partition(), volume, view.camera));
  }
  int dispatches_before = renderer.dispatches();
  std::optional<GpuCompositor> gpu_compositor;
  if (options.composite == CompositePath::gpu) gpu_compositor.emplace(renderer.final_image_device());
  RenderedViews images;
  images.eyes.resize(views.size());
  const int frames = int(options.frame_steps.size());
  Progress progress(frames > 1 && sequence.steps() > 1 ? "time step" : "frame", frames, options.quiet);
  int completed = 0;
  const std::string render_id = options.partials_dir.empty() ? "" : new_render_id();
  auto on_frame = [&](std::size_t index, MultiDeviceFrame&& frame) {
    auto composite_start = std::chrono::steady_clock::now();
    // The final-image device was dropped this frame: composite on the survivor that took its place.
    if (gpu_compositor && &gpu_compositor->device() != &renderer.final_image_device())
      gpu_compositor.emplace(renderer.final_image_device());
    for (std::size_t eye = 0; eye < views.size(); ++eye) {
      const std::vector<PartialImage>& partials = eye == 0 ? frame.partials : frame.second_eye_partials;
      std::vector<const PartialImage*> ordered;
      for (int brick : orders[eye]) ordered.push_back(&partials[std::size_t(brick)]);
      if (gpu_compositor)
        images.eyes[eye] = gpu_compositor->composite(ordered, scene.width, scene.height);
      else
        composite_front_to_back(ordered, images.eyes[eye], scene.width, scene.height);
    }
    report.frames.push_back({frame.render_ms, frame.readback_ms, ms_since(composite_start), frame.samples,
                             frame.upload_wait_ms, double(frame.uploaded_bytes), frame.step});
    for (const std::string& event : frame.events) {
      report.events.push_back(event);
      if (!options.quiet) std::cerr << "strata: " << event << "\n";
    }
    if (index + 1 == std::size_t(frames) && !options.partials_dir.empty())
      for (std::size_t eye = 0; eye < views.size(); ++eye) {
        Scene eye_scene = scene;
        eye_scene.camera = views[eye].camera;
        write_partials(*options.outputs, renderer, eye == 0 ? frame.partials : frame.second_eye_partials, eye_scene,
                       volume, options.partials_dir, render_id, views[eye].suffix);
      }
    if (sink) sink(int(index), frame.step, images);
    progress.update(++completed, std::to_string(int(report.frames.back().frame_ms())) + " ms");
  };
  renderer.render_steps(options.frame_steps, rays, scene.width, scene.height, scene.render, on_frame);
  report.dispatches = renderer.dispatches() - dispatches_before;
  report.uploads = renderer.uploads();  // bricks moved to surviving devices upload again
  report.devices_lost = renderer.devices_lost();
  return images;
}

}  // namespace strata::app
