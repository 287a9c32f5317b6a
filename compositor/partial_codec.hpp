#pragma once
// The wire format of partial images between compositing ranks: per partial its brick id, its rect
// and the pixels inside the rect only (the active pixels), so a small footprint costs little to send.
// Integers and floats travel in host byte order: all ranks are expected to share one architecture.
#include <cstddef>
#include <span>
#include <vector>

#include "partial_image.hpp"

namespace strata {

// Throws std::invalid_argument on a partial whose pixel count differs from its rect's area or
// whose rect has a negative size.
std::vector<std::byte> encode_partials(std::span<const PartialImage> partials);

// The inverse of encode_partials. Throws std::runtime_error on a malformed message: a wrong tag, a
// negative size, fewer or more bytes than the header promises.
std::vector<PartialImage> decode_partials(std::span<const std::byte> message);

}  // namespace strata
