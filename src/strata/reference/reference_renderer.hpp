#pragma once
// The CPU reference renderer: the same scene semantics as the GPU ray caster, in double precision,
// with exact trilinear interpolation of the voxels and the exact piecewise-linear transfer function
// (no table). Multithreaded over rows. Every accuracy claim in Strata is measured against it.
#include <cstdint>

#include "strata/core/camera.hpp"
#include "strata/core/image.hpp"
#include "strata/core/progress.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"

namespace strata {

struct ReferenceStats {
  uint64_t samples = 0;
  double render_ms = 0.0;
};

// Renders on the lattice and with the early termination that `settings` asks for.
// Rows are shared among the host's threads; control.progress hears of them as they finish ("reference
// rows"), and control.cancel stops the render within a row per thread (it throws Cancelled).
Image render_reference(const Volume& volume, const TransferFunction& transfer_function, const CameraRays& rays,
                       int width, int height, const RenderSettings& settings, ReferenceStats* stats = nullptr,
                       const WorkControl& control = {});

// Settings for ground truth: the step refined to at most an eighth of the smallest voxel spacing (the
// midpoint rule's error falls as step^2, so this is converged to about 1e-4 of the scene-step error on
// smooth data, see docs/optics.md) and termination only below a transmittance of 1e-7.
RenderSettings converged_settings(const Volume& volume, const RenderSettings& settings);

// Trilinear interpolation of the normalized voxel values at world position p, clamped to the edge as
// a sampler with CLAMP_TO_EDGE does.
double sample_trilinear(const Volume& volume, glm::dvec3 p);
// The same with the tricubic B-spline (render.filter "cubic"), indices clamped to the volume.
double sample_tricubic(const Volume& volume, glm::dvec3 p);

}  // namespace strata
