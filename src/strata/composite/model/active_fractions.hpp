#pragma once
// The model's coverage (composite_model.hpp) measured from real partial images: the layers that
// merge m consecutive partials of the visibility order (a kd subtree of bricks, as a rank's layer
// after its rounds), for m = 1, 2, 4, ... up to all of them, each fraction the mean over the groups.
#include <string>
#include <vector>

#include "strata/composite/model/composite_model.hpp"
#include "strata/core/partial_image.hpp"

namespace strata::model {

// Shares m / n of the n partials (or counts m, per_layer); `front_to_back` holds every brick's
// partial nearest first over a width x height image. Throws std::invalid_argument when it is empty.
Coverage measure_coverage(const std::vector<const PartialImage*>& front_to_back, int width, int height,
                          std::string name, bool per_layer = false);

}  // namespace strata::model
