#pragma once
// Whether one time step of a brick can contribute to the image. The partition judges emptiness once,
// cell by cell, on the volume it is built from; a time-varying volume changes under a fixed
// partition, so each step of each brick is judged again before it is uploaded, more coarsely (the
// value range of the whole resident box, ghosts included) but in one pass and conservatively: a
// brick called empty is transparent (Transparency, the one emptiness rule) on every value a sample
// inside it can take, for point samples and pre-integrated segments alike.
#include "strata/core/ray_cast_setup.hpp"
#include "strata/partition/transparency.hpp"
#include "strata/core/volume.hpp"

namespace strata {

bool step_brick_empty(const Volume& volume, const Transparency& transparency, const BrickRegion& region);

}  // namespace strata
