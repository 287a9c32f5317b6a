#pragma once
// Synthetic rank layers for the compositing benchmarks (`strata bench composite-ranks` and
// tools/icet_compare), kept in one place so that every benchmark composites the same pixels.
#include "strata/core/partial_image.hpp"
#include "strata/composite/strategies/strategy.hpp"

namespace strata {

// Rank `rank`'s layer of `ranks` on a size x size image, as a brick's footprint looks: a rect of 60%
// of the image at a rank-dependent place, active inside an ellipse (the volume's silhouette),
// transparent around it. Premultiplied, alpha in [0.2, 0.7]; deterministic for (rank, size).
PartialImage synthetic_layer(int rank, int ranks, int size);

// Brick r on rank r, nearest first in rank order: the visibility order of the synthetic layers.
CompositeOrder identity_order(int ranks);

}  // namespace strata
