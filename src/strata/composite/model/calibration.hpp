#pragma once
// The model's per-pixel costs measured on this machine: the codec and blend functions of
// run_length_codec.hpp timed on one thread over a size x size layer, buffers warmed first (the
// strategies keep theirs across frames, CompositeBuffers), the median of several runs.
#include <string>
#include <vector>

#include "strata/composite/model/composite_model.hpp"

namespace strata::model {

// One timed call: `pixels` it went over, its median `seconds`.
struct TimedOperation {
  std::string name;  // "scan", "encode", "decode", "blend runs", "blend dense", "paste"
  double pixels = 0.0;
  double seconds = 0.0;
};

// Times each operation (about 10 * repetitions calls in all). Throws std::invalid_argument for size < 16.
std::vector<TimedOperation> time_operations(int size, int repetitions);

// Per-pixel costs from the timed operations: each cost is one operation's seconds per pixel, and
// encode_active what "encode" (an active layer) takes beyond "scan" (an empty one). Throws
// std::invalid_argument when one is missing.
PixelCosts fit_pixel_costs(const std::vector<TimedOperation>& operations);

// What the costs predict for one of those operations (the model's reading of it).
double predicted_seconds(const PixelCosts& costs, const TimedOperation& operation);

}  // namespace strata::model
