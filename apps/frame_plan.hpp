#pragma once
// Which time steps `strata render` renders, in which order, and where each frame goes. `--frames N`
// renders N frames, frame i showing step i mod T (a static volume has T = 1: N timings of one image);
// `--frames all` renders every step once. When frames show more than one step, every --out path needs
// a frame pattern ("frames/%04d.exr"), formatted with the scene's step number.
#include <string>
#include <vector>

namespace strata::app {

struct FramePlan {
  std::vector<int> steps;       // the step of each frame, in order (0-based within the sequence)
  bool per_frame_outputs = false;  // every frame is written (the outputs are patterns)
};

// `frames`: "all" or a count in [1, 100000]; `steps`: the volume's time steps. Throws InputError
// for another --frames value, or outputs without a pattern where frames show several steps.
FramePlan plan_frames(const std::string& frames, int steps, const std::vector<std::string>& outputs);

// The outputs of a frame: each pattern formatted with `number`; names without a pattern unchanged.
std::vector<std::string> frame_outputs(const std::vector<std::string>& outputs, int number);

}  // namespace strata::app
