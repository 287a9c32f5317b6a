#pragma once
// What the viewer shows for a camera: a frame of the engine's Renderer, as `strata render` draws it
// (bricks on --devices logical devices, each eye composited in its own visibility order), laid out
// for the stereo mode. Mono and anaglyph eyes are the window's size; side by side, each eye
// is half the window's width with its own aspect, so the window keeps its size.
#include <memory>
#include <vector>

#include <strata/core/image.hpp>
#include <strata/render/renderer.hpp>
#include <strata/core/scene.hpp>
#include <strata/core/stereo.hpp>
#include <strata/io/volume_sequence.hpp>
#include "viewer/transfer_presets.hpp"
#include "viewer/window_level.hpp"

namespace strata::viewer {

struct ViewRequest {
  Camera camera;
  StereoMode mode = StereoMode::mono;  // mono, side_by_side or anaglyph
  int width = 0, height = 0;           // of the window
  int divisor = 1;                     // 2 renders every eye at half resolution (while moving)
  RenderSettings settings;             // settings.step: the step asked for
  // Raise the step to the smallest the renderer accepts for these eyes. Off only while the view is
  // the scene's own, so that a scene `strata render` refuses is refused here too.
  bool clamp_step = true;
  int step = 0;                        // the time step shown
  StereoSettings stereo;               // eye separation and convergence (the mode is `mode`)
};

class ViewRenderer {
 public:
  // The sequence must outlive the renderer; a static volume is a sequence of one step.
  ViewRenderer(const vk::Instance& instance, const Scene& scene, const VolumeSequence& sequence,
               RendererOptions options);
  int steps() const { return sequence_.steps(); }

  const Volume& volume() const { return volume_; }
  // The window's units: from step 0 as read (the description keeps no file header).
  const ValueUnits& units() const { return units_; }

  // The image to present: width/divisor x height/divisor (rounded down, at least 1).
  const Image& render(const ViewRequest& request);
  // The smallest step the renderer accepts for the request's eyes (smallest_step of each).
  double smallest_step(const ViewRequest& request) const;
  // The step the last render() used, and whether it was the smallest its eyes allow.
  double step_shown() const { return step_shown_; }
  bool step_shown_is_smallest() const { return step_shown_is_smallest_; }
  // The next transfer-function preset, under the window shown. For a static volume the renderer
  // rewrites its tables and emptiness and uploads only bricks that turn non-empty
  // (Renderer::set_transfer_function); a time-varying one sets its devices up again.
  void next_transfer_function();
  // The preset shown, squeezed into another window (window_level.hpp), by the same path as T.
  void set_window_level(WindowLevel wl);
  WindowLevel window_level() const { return window_level_; }
  // The last frame's statistics (samples, uploads), and the bricks: drawn (neither empty for the
  // transfer function nor clipped away), uploaded so far (a static volume's stay resident when a new
  // function or window empties them), of all.
  const FrameStats& stats() const { return frame_.stats; }
  int bricks_drawn() const;
  int bricks_uploaded() const { return renderer_.devices().uploads(); }
  int bricks() const;
  const std::string& transfer_function_name() const { return presets_[preset_].name; }

 private:
  const Scene& scene_;
  const VolumeSequence& sequence_;
  const Volume& volume_;  // the steps' description
  ValueUnits units_;
  std::vector<TransferPreset> presets_;
  std::size_t preset_ = 0;
  WindowLevel window_level_;
  Renderer renderer_;
  Frame frame_;  // reused across frames: the compositor writes into its images
  Image shown_;
  double step_shown_ = 0.0;
  bool step_shown_is_smallest_ = false;
};

}  // namespace strata::viewer
