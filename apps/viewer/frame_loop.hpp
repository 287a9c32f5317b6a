#pragma once
// The viewer's loop: gather input, move the camera, render (at half resolution while the camera
// moves, then once more at full resolution when it stops), present, and put the frame time in the
// title. A time-varying scene plays one step a frame (space: play/pause, '.': one step on). With
// nothing moving and nothing to refine it sleeps until the next event. Each frame is drawn at the
// window's framebuffer size (the swapchain is made anew when they differ); none while minimized. No
// key or drag can end the loop: the step keys stop at the limits the view allows, and the camera
// stays within the orbit controller's.
#include <functional>

#include <strata/core/camera_path.hpp>
#include <strata/core/scene.hpp>
#include "viewer/cut_plane.hpp"
#include "viewer/frame_timer.hpp"
#include "viewer/orbit_controller.hpp"
#include "viewer/overlay.hpp"
#include "viewer/presenter.hpp"
#include "viewer/view_renderer.hpp"
#include "viewer/window.hpp"
#include "viewer/window_level.hpp"

namespace strata::viewer {

struct LoopOptions {
  int frames = 0;        // stop after this many frames (0: when the window closes), drawing every one
  bool orbit = false;    // turn the camera a little every frame, as a left drag would (the benchmark)
  // Read the last frame back from the swapchain image for a screenshot: the last of `frames`, or
  // without them every frame (the one shown when the window closes is kept).
  bool keep_last = false;
  bool play = false;       // a time-varying scene starts playing (one step a frame)
  // K: the view as it stands (camera, stereo mode, the scene's separation and convergence), for a
  // camera path (`--record`). Without it K does nothing.
  std::function<void(const Keyframe&)> record;
};

class FrameLoop {
 public:
  // `overlay` (may be null) is drawn over every frame while shown; O shows and hides it.
  FrameLoop(Window& window, Presenter& presenter, ViewRenderer& renderer, const Scene& scene, StereoMode mode,
            LoopOptions options, Overlay* overlay = nullptr);
  // Returns the frame timings once the window closes or options.frames frames are drawn.
  const FrameTimer& run();

 private:
  bool apply(const InputEvents& input);  // true when the camera moved
  void on_typed(unsigned codepoint);
  void record_keyframe();
  ViewRequest request(bool half_resolution) const;  // the view as it stands, at the swapchain's size
  bool draw(bool half_resolution, bool read_back);  // false when nothing was drawn (resized, minimized)
  // The image last drawn, again, under an overlay laid out anew (the pointer moved over it).
  void redraw_overlay(bool read_back);
  bool present(const Image& image, int width, int height, bool read_back);  // with the overlay, if shown
  bool apply_overlay_edits();  // true when they change the picture: drawn as a drag is
  StereoKnobs stereo_knobs() const;
  std::string step_limit() const;

  Window& window_;
  Presenter& presenter_;
  ViewRenderer& renderer_;
  const Scene& scene_;
  LoopOptions options_;
  OrbitController controller_;
  StereoMode mode_;
  RenderSettings settings_;
  CutPlane cut_;
  const ValueUnits& units_;  // the window and level in the title: HU for a CT (the renderer's)
  double largest_step_;  // what ] stops at: the volume's diagonal (a sample or two a ray), or the scene's
  // Until the first input the view is the scene's own and its step is not clamped: a scene that
  // `strata render` refuses ends the viewer with the same message.
  bool touched_ = false;
  bool redraw_ = true;  // something other than the camera changed: draw at full resolution
  int step_ = 0;        // the time step shown
  bool playing_ = false;
  int keyframes_ = 0;  // recorded with K
  FrameTimer timer_;
  Overlay* overlay_;
  OverlayEdits edits_;               // made on the overlay in the last frame, applied in the next
  StereoSettings stereo_;            // the scene's, or the overlay's sliders'
  const Image* shown_ = nullptr;     // the last image drawn (the ViewRenderer's, valid until it renders)
  glm::ivec2 shown_size_{0};
  bool shown_half_ = false;
  bool overlay_toggled_ = false;     // O since the last present
};

}  // namespace strata::viewer
