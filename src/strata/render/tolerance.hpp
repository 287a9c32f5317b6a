#pragma once
// Rendering to an error budget (`--tolerance E`, render.tolerance): the settings whose image is within
// an RMSE of E of the converged reference, over linear premultiplied RGBA, at the least cost.
//
// How: a pilot. The view is rendered small (at most kPilotSize pixels on its longer side: the same
// field of view, so its rays sample the image plane as the full image's do) once by the converged
// reference (reference/converged_reference.hpp: the exact one where it applies), and then on one device with each candidate setting: base step, sampling levels, early
// termination, pre-integration. The cheapest candidate (samples taken, weighted by what a sample of its
// pipeline costs) whose pilot RMSE is at most kPilotMargin * E wins. The pilot's RMSE is the error
// estimate: it is the mean over a sample of the image's own rays, so it tracks the full image's RMSE
// (tests/test_tolerance.cpp checks it against the true error of full renders). The scene's model is
// kept: its shading and its filter (the cubic B-spline is another field, not a way to integrate this
// one) are never changed. docs/accuracy.md shows what it chooses and what it costs.
//
// Owns nothing after it returns (it makes its own one-device Renderer for the pilot). Any thread, one
// call per instance at a time. Throws InputError when no candidate meets E (the message says the best
// estimate reached), Cancelled on control.cancel, VulkanError from Vulkan.
#include <cstdint>
#include <string>
#include <vector>

#include "strata/core/progress.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"
#include "strata/render/views.hpp"
#include "strata/vk/instance.hpp"

namespace strata {

inline constexpr int kPilotSize = 96;
// The pilot's RMSE is a mean over about 9000 rays instead of the image's own: the margin keeps the
// full image's error under E when the pilot's sample of rays is a little kinder than the whole.
inline constexpr double kPilotMargin = 0.8;

struct ToleranceCandidate {
  RenderSettings settings;
  double rmse = 0.0;          // on the pilot, against the pilot's reference
  std::uint64_t samples = 0;  // on the pilot
  double cost = 0.0;          // samples times the relative cost of a sample of its pipeline
};

struct ToleranceChoice {
  double tolerance = 0.0;
  RenderSettings settings;      // the view's settings with the chosen step, levels, termination, pre-integration
  double estimated_rmse = 0.0;  // of `settings`: its pilot RMSE plus the pilot reference's RMS error bound
  int pilot_width = 0, pilot_height = 0;
  std::string reference;        // what the pilot was compared with: "exact" or "lattice" (the converged lattice)
  double reference_bound = 0.0; // the pilot reference's own RMS error bound (0 where it states none)
  std::vector<ToleranceCandidate> tried;  // in the order rendered
  double choose_ms = 0.0;
};

// Chooses for view.step of `volume` as seen by view.camera (for stereo, by the left eye: both eyes
// see the same volume from nearly the same place). `tolerance` > 0.
ToleranceChoice choose_for_tolerance(const vk::Instance& instance, const Volume& volume,
                                     const TransferFunction& transfer_function, const View& view, double tolerance,
                                     const WorkControl& control = {});

}  // namespace strata
