#pragma once
// Whether one time step of a brick can contribute to the image. The partition judges emptiness once,
// cell by cell, on the volume it is built from; a time-varying volume changes under a fixed
// partition, so each step of each brick is judged again before it is uploaded, more coarsely (the
// value range of the whole resident box, ghosts included) but in one pass and conservatively: a
// brick called empty has sigma 0 on every value a sample inside it can take.
#include "ray_cast_setup.hpp"
#include "transfer_function.hpp"
#include "volume.hpp"

namespace strata {

bool step_brick_empty(const Volume& volume, const TransferFunction& tf, const BrickRegion& region);

}  // namespace strata
