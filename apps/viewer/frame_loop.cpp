#include "viewer/frame_loop.hpp"

#include <algorithm>
#include <cstdio>

#include "viewer/display_pixels.hpp"

namespace strata::viewer {
namespace {

constexpr glm::dvec2 kOrbitPerFrame{8.0, 0.0};  // pixels of left drag: 2 degrees a frame
constexpr double kCutStep = 1.0 / 32.0;         // of the volume's diagonal, per + or -

StereoMode next_stereo_mode(StereoMode mode, const Camera& camera) {
  if (camera.projection != Projection::perspective) return StereoMode::mono;  // no eye point, no parallax
  switch (mode) {
    case StereoMode::mono: return StereoMode::side_by_side;
    case StereoMode::side_by_side: return StereoMode::anaglyph;
    default: return StereoMode::mono;
  }
}

}  // namespace

FrameLoop::FrameLoop(Window& window, Presenter& presenter, ViewRenderer& renderer, const Scene& scene,
                     StereoMode mode, LoopOptions options, Overlay* overlay)
    : window_(window),
      presenter_(presenter),
      renderer_(renderer),
      scene_(scene),
      options_(options),
      controller_(scene.camera, renderer.volume().box_lo(), renderer.volume().box_hi()),
      mode_(mode),
      settings_(scene.render),
      units_(renderer.units()),
      largest_step_(std::max(scene.render.step, glm::length(renderer.volume().extent()))),
      playing_(options.play && renderer.steps() > 1),
      overlay_(overlay),
      stereo_(scene.stereo) {}

const FrameTimer& FrameLoop::run() {
  bool last_was_half = false;
  while (!window_.should_close() && (options_.frames == 0 || timer_.frames() < options_.frames)) {
    // Sleep only when there is nothing to draw: no benchmark frames, no change, nothing to refine.
    // A minimized window has nothing to draw into: sleep until it is restored.
    const bool minimized = size_change(window_.framebuffer_size(), presenter_.extent()) == SizeChange::minimized;
    const bool settling = overlay_ && overlay_->settling();
    const bool idle =
        minimized || (options_.frames == 0 && !redraw_ && !last_was_half && !edits_.any() && !settling);
    window_.set_pointer_taken(overlay_ && overlay_->wants_pointer());
    bool moved = apply(window_.poll(idle));
    moved = apply_overlay_edits() || moved;
    if (options_.orbit) {
      controller_.orbit(kOrbitPerFrame);
      moved = touched_ = true;
    }
    if (playing_ && timer_.frames() > 0) {
      step_ = (step_ + 1) % renderer_.steps();
      redraw_ = true;
    }
    const bool last = options_.frames == 0 || timer_.frames() + 1 == options_.frames;
    if (!moved && !redraw_ && !last_was_half && options_.frames == 0) {
      // The pointer moved over the overlay, or O: the last image again, under the overlay drawn anew.
      if (overlay_ && (overlay_->shown() || overlay_toggled_) && !minimized) redraw_overlay(options_.keep_last);
      overlay_toggled_ = false;
      continue;
    }
    if (!draw(moved, last && options_.keep_last)) {  // resized or minimized: draw again at the new size
      redraw_ = true;
      continue;
    }
    last_was_half = moved;
    redraw_ = false;
    overlay_toggled_ = false;
  }
  return timer_;
}

bool FrameLoop::apply(const InputEvents& input) {
  if (input.any()) touched_ = true;
  if (input.resized) redraw_ = true;
  for (unsigned codepoint : input.typed) on_typed(codepoint);
  if (input.orbit != glm::dvec2(0.0)) controller_.orbit(input.orbit);
  if (input.pan != glm::dvec2(0.0)) controller_.pan(input.pan, int(presenter_.extent().height));
  if (input.zoom != 0.0) controller_.zoom(input.zoom);
  if (input.cut != 0.0 && cut_.active()) {  // a drag across the window moves the plane by the volume's size
    cut_.push(input.cut * glm::length(renderer_.volume().extent()) / double(presenter_.extent().height),
              settings_.clip);
    redraw_ = true;
  }
  const bool windowed = input.window_level != glm::dvec2(0.0);
  if (windowed) {  // a drag like the camera's: drawn at the moving resolution, refined when it stops
    const VkExtent2D extent = presenter_.extent();
    renderer_.set_window_level(dragged(renderer_.window_level(), input.window_level.x, input.window_level.y,
                                       double(extent.width), double(extent.height)));
  }
  return windowed || input.orbit != glm::dvec2(0.0) || input.pan != glm::dvec2(0.0) || input.zoom != 0.0;
}

void FrameLoop::on_typed(unsigned codepoint) {
  redraw_ = true;
  switch (codepoint) {
    case 's': case 'S': mode_ = next_stereo_mode(mode_, controller_.camera()); break;
    case '[': settings_.step = std::max(0.5 * settings_.step, renderer_.smallest_step(request(false))); break;
    case ']': settings_.step = std::min(2.0 * settings_.step, largest_step_); break;
    case 't': case 'T': renderer_.next_transfer_function(); break;
    case 'c': case 'C': cut_.toggle(controller_.camera(), settings_.clip); break;
    case '+': case '=': cut_.push(kCutStep * glm::length(renderer_.volume().extent()), settings_.clip); break;
    case '-': cut_.push(-kCutStep * glm::length(renderer_.volume().extent()), settings_.clip); break;
    case 'k': case 'K': record_keyframe(); break;
    case 'w': case 'W': renderer_.set_window_level({}); break;
    case 'o': case 'O':  // the volume is as it was: only the overlay changes (redraw_overlay)
      if (overlay_) overlay_->toggle();
      overlay_toggled_ = overlay_ != nullptr;
      redraw_ = false;
      break;
    case ' ': playing_ = !playing_ && renderer_.steps() > 1; break;
    case '.':
      playing_ = false;
      step_ = (step_ + 1) % renderer_.steps();
      break;
    default: redraw_ = false;
  }
}

// The camera shown (the scene's own, bit for bit, until the first move) and the stereo settings it is
// shown with; the title then counts the keyframes, so a redraw follows.
void FrameLoop::record_keyframe() {
  if (!options_.record) {
    redraw_ = false;
    return;
  }
  Keyframe key{controller_.camera(), stereo_};
  key.stereo.mode = mode_;
  options_.record(key);
  ++keyframes_;
}

ViewRequest FrameLoop::request(bool half_resolution) const {
  const VkExtent2D extent = presenter_.extent();
  return {controller_.camera(), mode_, int(extent.width), int(extent.height), half_resolution ? 2 : 1, settings_,
          touched_, step_, stereo_};
}

std::string FrameLoop::step_limit() const {
  if (renderer_.step_shown_is_smallest()) return "smallest for this view";
  return settings_.step >= largest_step_ ? "largest" : "";
}

bool FrameLoop::draw(bool half_resolution, bool read_back) {
  const VkExtent2D window = window_.framebuffer_size();
  switch (size_change(window, presenter_.extent())) {
    case SizeChange::minimized: return false;
    case SizeChange::resized: presenter_.resize(window); break;
    case SizeChange::none: break;
  }
  timer_.start_frame();
  const ViewRequest view = request(half_resolution);
  const Image& image = renderer_.render(view);
  shown_ = &image;
  shown_size_ = {view.width, view.height};
  shown_half_ = half_resolution;
  if (!present(image, view.width, view.height, read_back)) return false;
  timer_.end_frame();
  window_.set_title(window_title({view.width, view.height, timer_.recent_ms(), to_string(mode_),
                                  renderer_.transfer_function_name(), renderer_.step_shown(), step_limit(),
                                  half_resolution, step_, renderer_.steps(), cut_.describe(), keyframes_,
                                  units_.describe(renderer_.window_level())}));
  return true;
}

bool FrameLoop::present(const Image& image, int width, int height, bool read_back) {
  if (overlay_ && overlay_->shown()) {
    const FrameStats& stats = renderer_.stats();
    char view[96];
    std::snprintf(view, sizeof view, "%s, step %.4g%s", to_string(mode_).c_str(), renderer_.step_shown(),
                  shown_half_ ? ", moving: half resolution" : "");
    const OverlayStats shown{timer_.recent_ms(),
                             stats.render_ms > 0.0 ? double(stats.samples) / (stats.render_ms * 1e-3) : 0.0,
                             renderer_.bricks_drawn(), renderer_.bricks_uploaded(), renderer_.bricks(), view};
    OverlayEdits edits = overlay_->build(shown, renderer_.window_level(), units_, stereo_knobs());
    if (edits.window_level) edits_.window_level = edits.window_level;
    if (edits.stereo) edits_.stereo = edits.stereo;
  }
  const vk::PixelOrder order = presenter_.format().order;
  auto fill = [&](std::byte* pixels) {
    encode_for_display(image, scene_.render.background, order, width, height, pixels);
  };
  return presenter_.present(fill, read_back, window_.framebuffer_size());
}

void FrameLoop::redraw_overlay(bool read_back) {
  const VkExtent2D extent = presenter_.extent();
  if (shown_ == nullptr || shown_size_ != glm::ivec2(int(extent.width), int(extent.height)) ||
      size_change(window_.framebuffer_size(), extent) != SizeChange::none) {
    redraw_ = true;  // nothing of this size to show again: render
    return;
  }
  present(*shown_, shown_size_.x, shown_size_.y, read_back);
}

bool FrameLoop::apply_overlay_edits() {
  const bool changed = edits_.any();
  if (edits_.window_level) renderer_.set_window_level(*edits_.window_level);
  if (edits_.stereo) {
    stereo_.eye_separation = edits_.stereo->eye_separation;
    stereo_.convergence = edits_.stereo->convergence;
  }
  edits_ = {};
  return changed;
}

// What the stereo sliders start from: the scene's or the flags' settings, else the defaults each
// frame's camera gives (StereoSettings).
StereoKnobs FrameLoop::stereo_knobs() const {
  if (mode_ == StereoMode::mono) return {};
  const Camera& camera = controller_.camera();
  const double convergence = stereo_.convergence.value_or(glm::length(camera.target - camera.eye));
  return {true, stereo_.eye_separation.value_or(convergence / 30.0), convergence};
}

}  // namespace strata::viewer
