#pragma once
// Direct-send sort-last compositing: every rank sends its partial images to the root, which blends
// all of them in visibility order. The simplest exchange (the root receives every active pixel), and
// the baseline that binary swap or radix-k must beat. Written against Communicator only.
#include <span>
#include <vector>

#include "communicator.hpp"
#include "image.hpp"
#include "partial_image.hpp"

namespace strata {

// Every rank calls this with its own partials. `front_to_back_bricks` is the visibility order of all
// bricks (nearest first; the same on every rank). The root returns the composited width x height
// image, equal bit for bit to composite_front_to_back over all partials in that order; other ranks
// return an empty Image. Empty partials do not travel; a rank with none sends an empty message.
//
// The root throws std::runtime_error if a partial's brick is not in the order or arrives twice, or
// its rect leaves the image; std::invalid_argument on a bad root or an order that repeats a brick.
// A rank that throws before sending leaves the root waiting: transports decide how to abort.
Image direct_send_composite(Communicator& communicator, std::vector<PartialImage> local,
                            std::span<const int> front_to_back_bricks, int width, int height, int root = 0);

}  // namespace strata
