#pragma once
// `strata render --error-estimate`: the step-size error of a finished render, from a second render of
// a centred tile of the same pixels at half the step (render_error.hpp, docs/accuracy.md).
#include "camera.hpp"
#include "image.hpp"
#include "render_report.hpp"
#include "scene.hpp"
#include "volume.hpp"
#include "vulkan/instance.hpp"

namespace strata::app {

// `full` is the image rendered with `rays` and scene.render (one eye). Renders the tile on its own
// logical device, the whole volume as one brick, with the scene's early termination.
StepErrorRecord estimate_render_step_error(const vk::Instance& instance, const Scene& scene, const Volume& volume,
                                           const CameraRays& rays, const Image& full);

}  // namespace strata::app
