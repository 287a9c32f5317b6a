#pragma once
// The viewer's loop: gather input, move the camera, render (at half resolution while the camera
// moves, then once more at full resolution when it stops), present, and put the frame time in the
// title. A time-varying scene plays one step a frame (space: play/pause, '.': one step on). With nothing moving and nothing to refine it sleeps until the next event.
#include "scene.hpp"
#include "viewer/frame_timer.hpp"
#include "viewer/orbit_controller.hpp"
#include "viewer/presenter.hpp"
#include "viewer/view_renderer.hpp"
#include "viewer/window.hpp"

namespace strata::viewer {

struct LoopOptions {
  int frames = 0;        // stop after this many frames (0: when the window closes), drawing every one
  bool orbit = false;    // turn the camera a little every frame, as a left drag would (the benchmark)
  bool keep_last = false;  // read the last frame back from the swapchain image for a screenshot
  bool play = false;       // a time-varying scene starts playing (one step a frame)
};

class FrameLoop {
 public:
  FrameLoop(Window& window, Presenter& presenter, ViewRenderer& renderer, const Scene& scene, StereoMode mode,
            LoopOptions options);
  // Returns the frame timings once the window closes or options.frames frames are drawn.
  const FrameTimer& run();

 private:
  bool apply(const InputEvents& input);  // true when the camera moved
  void on_typed(unsigned codepoint);
  bool draw(bool half_resolution, bool read_back);

  Window& window_;
  Presenter& presenter_;
  ViewRenderer& renderer_;
  const Scene& scene_;
  LoopOptions options_;
  OrbitController controller_;
  StereoMode mode_;
  RenderSettings settings_;
  bool redraw_ = true;  // something other than the camera changed: draw at full resolution
  int step_ = 0;        // the time step shown
  bool playing_ = false;
  FrameTimer timer_;
};

}  // namespace strata::viewer
