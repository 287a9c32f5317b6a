#pragma once
// Synthetic volumes: test signals with known values, made on the host.
#include <glm/glm.hpp>

#include "strata/core/scene.hpp"
#include "strata/core/volume.hpp"

namespace strata {

// The Marschner-Lobb test signal (f_M = 6, alpha = 0.25) on [-1, 1]^3, with values in [0, 1].
double marschner_lobb(double x, double y, double z);

// Three Gaussian blobs circling the z axis on [-1, 1]^3, pulsing in size, at `phase` in [0, 1) of their
// period: sum of exp(-|p - c_i|^2 / (2 r_i^2)), clamped to 1, with a_i = 2 pi (phase + i / 3),
// c_i = (0.5 cos a_i, 0.5 sin a_i, 0.4 sin 2 a_i) and r_i = 0.22 (1 + 0.3 sin a_i). Step t of a
// blobs volume of T steps is phase t / T, so playback loops.
double blobs(glm::dvec3 p, double phase);

// Generates source.generator's volume with source.dims and source.type, over a box of
// dims * spacing world units. Voxel (i, j, k) holds the signal at its cell centre. Integer types are
// quantized by rounding, so Volume::normalized returns the signal within half a quantum; float32
// stores the signal itself with value_range (0, 1). Throws InputError for a source without a
// generator, dims outside [1, 65536], or more than max_volume_bytes.
// `step` is the time step of a time-varying generator (blobs), ignored by the others.
Volume generate_volume(const VolumeSource& source, glm::dvec3 spacing, int step = 0);

}  // namespace strata
