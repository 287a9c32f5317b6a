#pragma once
// Front-to-back "over" of partial images, on the host: the compositor's CPU path. Only the pixels
// inside each partial's rectangle are read. Rows are split over threads; each pixel blends its
// partials in the given order, so the result does not depend on the thread count. Any thread may call
// it (it owns nothing between calls). It throws nothing of its own: each partial's pixels must fill
// its rectangle, which the partial files and the strategies' codecs check before a partial gets here.
#include <span>

#include "strata/core/image.hpp"
#include "strata/core/partial_image.hpp"

namespace strata {

// `front_to_back` lists the partials in visibility order (nearest first); empty ones are skipped.
Image composite_front_to_back(std::span<const PartialImage* const> front_to_back, int width, int height,
                              int threads = 0);

// The same into `out`, reused across frames: a fresh image's first write pays page faults (1-2 GB/s
// on this machine), a reused one is cleared at memory speed. Resized if its size differs.
void composite_front_to_back(std::span<const PartialImage* const> front_to_back, Image& out, int width, int height,
                             int threads = 0);

// Bytes of partial pixels a composite reads: the throughput measure of `strata bench composite`.
std::size_t partial_bytes(std::span<const PartialImage* const> partials);

}  // namespace strata
