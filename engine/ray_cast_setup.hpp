#pragma once
// What the ray caster's shader is given for one view: rays, lattice, value mapping and limits. The CPU
// reference takes the same numbers so that both walk the same lattice.
#include "camera.hpp"
#include "ray_cast_params.h"
#include "scene.hpp"
#include "volume.hpp"

namespace strata {

// Texels in the GPU transfer-function table, interpolated linearly in the shader. That reproduces
// the piecewise-linear function exactly where its breakpoints fall on texels, and within
// slope_change * h / 4 elsewhere (h = 1 / 4095).
inline constexpr int kTransferTableSize = 4096;

// The rays, lattice and mapping the shader needs. Throws InputError when the step is so small that a
// ray through the box would take more than 2^24 samples (float lattice indices stop being exact).
shared::RayCastParams make_ray_cast_params(const Volume& volume, const CameraRays& rays, int width, int height,
                                           const RenderSettings& settings);
// Early-termination depth -ln(T) for a transmittance threshold; 0 disables termination.
double termination_depth(double ert_transmittance);

}  // namespace strata
