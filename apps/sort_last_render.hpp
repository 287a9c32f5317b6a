#pragma once
// The GPU path of `strata render`: bricks on one or more logical devices, composited in visibility
// order, optionally writing each partial image for `strata composite`.
#include <string>
#include <vector>

#include "image.hpp"
#include "render_report.hpp"
#include "scene.hpp"
#include "volume.hpp"
#include "vulkan/instance.hpp"

namespace strata::app {

enum class CompositePath { cpu, gpu };

struct SortLastOptions {
  int devices = 1;
  int bricks_per_device = 1;
  int frames = 1;
  CompositePath composite = CompositePath::cpu;
  std::string partials_dir;  // empty: no partial files
  bool quiet = false;
};

// The composited image of each eye: one for mono, left and right for a stereo scene.
struct RenderedViews {
  std::vector<Image> eyes;
};

RenderedViews render_sort_last(const Scene& scene, const Volume& volume, const vk::Instance& instance,
                               const SortLastOptions& options, RenderReport& report);

}  // namespace strata::app
