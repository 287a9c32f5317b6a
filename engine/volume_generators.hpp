#pragma once
// Synthetic volumes: test signals with known values, made on the host.
#include <glm/glm.hpp>

#include "scene.hpp"
#include "volume.hpp"

namespace strata {

// The Marschner-Lobb test signal (f_M = 6, alpha = 0.25) on [-1, 1]^3, with values in [0, 1].
double marschner_lobb(double x, double y, double z);

// Generates source.generator's volume with source.dims and source.type, over a box of
// dims * spacing world units. Voxel (i, j, k) holds the signal at its cell centre. Integer types are
// quantized by rounding, so Volume::normalized returns the signal within half a quantum; float32
// stores the signal itself with value_range (0, 1). Throws InputError for a source without a
// generator, dims outside [1, 65536], or more than max_volume_bytes.
Volume generate_volume(const VolumeSource& source, glm::dvec3 spacing);

}  // namespace strata
