#pragma once
// The GPU path of `strata render`: bricks on one or more logical devices, composited in visibility
// order, optionally writing each partial image for `strata composite`.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <strata/core/image.hpp>
#include <strata/render/multi_device_renderer.hpp>
#include <strata/render/renderer.hpp>
#include "output_files.hpp"
#include "render_report.hpp"
#include <strata/core/scene.hpp>
#include <strata/partition/residency.hpp>
#include <strata/core/volume.hpp>
#include <strata/io/volume_sequence.hpp>
#include <strata/vk/instance.hpp>

namespace strata::app {

enum class CompositePath { cpu, gpu };

// What a debug image shows instead of the plain render: `bricks` tints each brick's partial image by
// its brick's colour before compositing (composite/brick_tint.hpp).
enum class DebugImage { none, bricks };

struct SortLastOptions {
  int devices = 1;
  int bricks_per_device = 1;
  std::vector<int> frame_steps{0};  // the time step of each frame (frame_plan.hpp)
  Residency residency = Residency::automatic;
  int prefetch = 2;
  Partition partition = Partition::bricks;
  std::optional<std::uint64_t> device_memory;  // bytes per device
  CompositePath composite = CompositePath::cpu;
  std::string partials_dir;  // empty: no partial files
  OutputSet* outputs = nullptr;  // where the partial files are written (needed with partials_dir)
  DebugImage debug = DebugImage::none;
  bool quiet = false;
};

// The composited image of each eye: one for mono, left and right for a stereo scene.
struct RenderedViews {
  std::vector<Image> eyes;
};

// Called with each frame's views as it is done (with --partition time, frames of different devices
// interleave), from one thread at a time.
using FrameSink = std::function<void(int frame, int step, const RenderedViews& views)>;

// The renderer's options for `options` (STRATA_FAULT read from the environment).
RendererOptions renderer_options(const SortLastOptions& options);
MultiDeviceOptions multi_device_options(const SortLastOptions& options);

// What `renderer` is, into `report` (device, bricks, residency, queues); prints its notes unless quiet.
void describe_renderer(const MultiDeviceRenderer& renderer, const Scene& scene, const SortLastOptions& options,
                       RenderReport& report);

// Renders options.frame_steps of `sequence`; returns the last frame's views.
RenderedViews render_sort_last(const Scene& scene, const VolumeSequence& sequence, const vk::Instance& instance,
                               const SortLastOptions& options, const FrameSink& sink, RenderReport& report);

}  // namespace strata::app
