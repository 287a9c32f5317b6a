#pragma once
// `strata render --error-estimate`: the step-size error of a finished render, from a second render of
// a centred tile of the same pixels at half the step (render_error.hpp, docs/accuracy.md).
#include <strata/core/camera.hpp>
#include <strata/core/image.hpp>
#include "render_report.hpp"
#include <strata/core/scene.hpp>
#include <strata/core/volume.hpp>
#include <strata/vk/instance.hpp>

namespace strata::app {

// `full` is the image rendered with `rays` and scene.render (one eye). Renders the tile on its own
// logical device, the whole volume as one brick, with the scene's early termination.
StepErrorRecord estimate_render_step_error(const vk::Instance& instance, const Scene& scene, const Volume& volume,
                                           const CameraRays& rays, const Image& full);

}  // namespace strata::app
