#pragma once
// Frame times for the window title and the --frames benchmark: a running mean over the last frames
// (a single frame's time jumps with the half-resolution frames) and the totals since the first frame.
#include <chrono>
#include <deque>
#include <string>

namespace strata::viewer {

class FrameTimer {
 public:
  void start_frame() { start_ = std::chrono::steady_clock::now(); }
  void end_frame();
  double recent_ms() const;  // mean of the last kWindow frames
  int frames() const { return frames_; }
  // Frames per second over every frame but the first, which pays for pipeline and cache warm-up.
  double fps_after_first() const;

 private:
  static constexpr std::size_t kWindow = 10;
  std::chrono::steady_clock::time_point start_;
  std::deque<double> recent_;
  int frames_ = 0;
  double total_after_first_ms_ = 0.0;
};

struct TitleInfo {
  int width = 0, height = 0;  // of the image shown
  double frame_ms = 0.0;
  std::string stereo, transfer_function;
  double step = 0.0;
  std::string step_limit;  // "smallest for this view" or "largest" when a step key is at its end
  bool half_resolution = false;
  int time_step = 0, time_steps = 1;  // shown as "t 3/16" when there are several
  std::string cut;  // the cut plane (cut_plane.hpp), when on
  int keyframes = 0;  // recorded with K (--record), shown as "keyframes 2" once there is one
  std::string window_level;  // "W 400 L 40 HU" (window_level.hpp)
};

// "strata view: 512x512, 140.2 ms (7.1 fps), mono, step 0.0078 (largest), tf scene, W 1 L 0.5 [moving: half
// resolution]"
std::string window_title(const TitleInfo& info);

}  // namespace strata::viewer
