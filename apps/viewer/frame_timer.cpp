#include "viewer/frame_timer.hpp"

#include <cstdio>
#include <string>
#include <numeric>

namespace strata::viewer {

void FrameTimer::end_frame() {
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  recent_.push_back(ms);
  if (recent_.size() > kWindow) recent_.pop_front();
  if (frames_ > 0) total_after_first_ms_ += ms;
  ++frames_;
}

double FrameTimer::recent_ms() const {
  return recent_.empty() ? 0.0 : std::accumulate(recent_.begin(), recent_.end(), 0.0) / double(recent_.size());
}

double FrameTimer::fps_after_first() const {
  return total_after_first_ms_ > 0.0 ? 1000.0 * double(frames_ - 1) / total_after_first_ms_ : 0.0;
}

std::string window_title(const TitleInfo& info) {
  const std::string limit = info.step_limit.empty() ? "" : " (" + info.step_limit + ")";
  char text[320];
  const std::string window_level = info.window_level.empty() ? "" : ", " + info.window_level;
  std::snprintf(text, sizeof text, "strata view: %dx%d, %.1f ms (%.1f fps), %s, step %.4g%s, tf %s%s%s", info.width,
                info.height, info.frame_ms, info.frame_ms > 0.0 ? 1000.0 / info.frame_ms : 0.0, info.stereo.c_str(),
                info.step, limit.c_str(), info.transfer_function.c_str(), window_level.c_str(),
                info.half_resolution ? " [moving: half resolution]" : "");
  std::string title = text;
  if (info.time_steps > 1)
    title += ", t " + std::to_string(info.time_step) + "/" + std::to_string(info.time_steps);
  if (!info.cut.empty()) title += ", " + info.cut;
  if (info.keyframes > 0) title += ", keyframes " + std::to_string(info.keyframes);
  return title;
}

}  // namespace strata::viewer
