#include "viewer/view_renderer.hpp"

#include <algorithm>

#include <strata/core/ray_cast_setup.hpp>
#include <strata/io/stereo_images.hpp>

namespace strata::viewer {
namespace {

glm::ivec2 eye_size(const ViewRequest& request) {
  const int columns = request.mode == StereoMode::side_by_side ? 2 : 1;
  return {std::max(1, request.width / columns / request.divisor), std::max(1, request.height / request.divisor)};
}

// The engine's view of a request: each eye's size, the pair for side by side and anaglyph.
View view_of_request(const ViewRequest& request) {
  const glm::ivec2 size = eye_size(request);
  View view{request.camera, request.stereo, size.x, size.y, request.settings, request.step};
  view.stereo.mode = request.mode == StereoMode::mono ? StereoMode::mono : StereoMode::separate;
  return view;
}

double smallest_step_of(const Volume& volume, const View& view) {
  double smallest = 0.0;
  for (const EyeView& eye : eye_views(view)) smallest = std::max(smallest, strata::smallest_step(volume, eye.rays));
  return smallest;
}

}  // namespace

ViewRenderer::ViewRenderer(const vk::Instance& instance, const Scene& scene, const VolumeSequence& sequence,
                           RendererOptions options)
    : scene_(scene),
      sequence_(sequence),
      volume_(sequence.description()),
      units_(*sequence.load(0)),
      presets_(transfer_presets(scene.transfer_function, *sequence.load(0))),
      renderer_(instance, sequence, presets_[0].function, [&] {
        options.settings = scene.render;
        return options;
      }()) {}

void ViewRenderer::next_transfer_function() {
  preset_ = (preset_ + 1) % presets_.size();
  renderer_.set_transfer_function(windowed(presets_[preset_].function, window_level_));
}

void ViewRenderer::set_window_level(WindowLevel wl) {
  window_level_ = wl;
  renderer_.set_transfer_function(windowed(presets_[preset_].function, window_level_));
}

// Bricks neither empty nor clipped away: those dispatched (MultiDeviceRenderer::brick_empty).
int ViewRenderer::bricks_drawn() const { return bricks() - renderer_.devices().empty_bricks(); }

int ViewRenderer::bricks() const { return int(renderer_.devices().partition().bricks().size()); }

double ViewRenderer::smallest_step(const ViewRequest& request) const {
  return smallest_step_of(volume_, view_of_request(request));
}

const Image& ViewRenderer::render(const ViewRequest& request) {
  View view = view_of_request(request);
  view.step = request.step % sequence_.steps();
  const double smallest = smallest_step_of(volume_, view);
  if (request.clamp_step) view.settings.step = std::max(view.settings.step, smallest);
  renderer_.render(view, frame_);  // a step that reads further past the bricks holds more ghosts first
  step_shown_ = view.settings.step;
  step_shown_is_smallest_ = view.settings.step <= smallest;
  if (request.mode == StereoMode::side_by_side) shown_ = side_by_side(frame_.eyes[0], frame_.eyes[1]);
  if (request.mode == StereoMode::anaglyph) shown_ = anaglyph_dubois(frame_.eyes[0], frame_.eyes[1]);
  return request.mode == StereoMode::mono ? frame_.eyes[0] : shown_;
}

}  // namespace strata::viewer
