#pragma once
// Which time steps `strata render` renders, in which order, and where each frame goes. `--frames N`
// renders N frames, frame i showing step i mod T (a static volume has T = 1: N timings of one image);
// `--frames all` renders every step once. When frames show more than one step, every --out path needs
// a frame pattern ("frames/%04d.exr"), formatted with the scene's step number.
//
// The pattern rule, for one process and for MPI alike: an --out whose file name has one integer
// conversion (format_step_pattern: %d, %04d, ...; %% a literal %) is a pattern, and every frame is
// written to it under its step number, so a one-step or static run writes one file (step 0 of a
// static volume: frames/0000.exr), never a file named "%04d". The folder part is taken as it is: a
// conversion there is refused (exit 2), as it would make one folder per step.
#include <string>
#include <vector>

namespace strata::app {

struct FramePlan {
  std::vector<int> steps;       // the step of each frame, in order (0-based within the sequence)
  bool per_frame_outputs = false;  // every frame is written (some outputs are patterns)
};

// Whether `out` is a frame pattern (above). Throws InputError naming --out for a conversion in a
// folder part of the path.
bool is_frame_pattern(const std::string& out);

// `frames`: "all" or a count in [1, 100000]; `steps`: the volume's time steps. Throws InputError
// for another --frames value, a pattern in a folder part, or outputs without a pattern where frames
// show several steps.
FramePlan plan_frames(const std::string& frames, int steps, const std::vector<std::string>& outputs);

// The outputs of a frame showing scene step `number`: each pattern formatted with it; names without a
// pattern unchanged. Also the outputs of a run's single write (per_frame_outputs false), so that a
// pattern is never written literally.
std::vector<std::string> frame_outputs(const std::vector<std::string>& outputs, int number);

}  // namespace strata::app
