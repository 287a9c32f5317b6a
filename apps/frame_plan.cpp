#include "frame_plan.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <strata/core/scene.hpp>
#include <strata/io/volume_sequence.hpp>

namespace strata::app {
namespace {

bool has_conversion(const std::string& text) {
  try {
    format_step_pattern(text, 0);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

int frame_count(const std::string& frames, int steps) {
  if (frames == "all") return steps;
  std::size_t used = 0;
  int count = 0;
  try {
    count = std::stoi(frames, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != frames.size() || used == 0 || count < 1 || count > 100000)
    throw InputError("--frames: expected a count in [1, 100000] or \"all\", got \"" + frames + "\"");
  return count;
}

}  // namespace

bool is_frame_pattern(const std::string& out) {
  const std::filesystem::path path(out);
  if (has_conversion(path.parent_path().string()))
    throw InputError("--out " + out + ": a frame pattern may only be in the file name, not in the folder " +
                     path.parent_path().string());
  return has_conversion(path.filename().string());
}

FramePlan plan_frames(const std::string& frames, int steps, const std::vector<std::string>& outputs) {
  FramePlan plan;
  const int count = frame_count(frames, steps);
  for (int i = 0; i < count; ++i) plan.steps.push_back(i % steps);
  const bool several_steps = std::min(count, steps) > 1;
  for (const std::string& out : outputs) {
    if (is_frame_pattern(out)) {
      plan.per_frame_outputs = true;
    } else if (several_steps) {
      throw InputError("--out " + out + ": the frames show " + std::to_string(std::min(count, steps)) +
                       " time steps; name the files with a frame pattern such as frames/%04d.exr");
    }
  }
  return plan;
}

std::vector<std::string> frame_outputs(const std::vector<std::string>& outputs, int number) {
  std::vector<std::string> named;
  for (const std::string& out : outputs) {
    const std::filesystem::path path(out);
    named.push_back(is_frame_pattern(out)
                        ? (path.parent_path() / format_step_pattern(path.filename().string(), number)).string()
                        : out);
  }
  return named;
}

}  // namespace strata::app
