#include "strata/reference/converged_reference.hpp"

#include "strata/reference/exact_reference.hpp"
#include "strata/reference/reference_renderer.hpp"

namespace strata {

ConvergedReference render_converged_reference(const Volume& volume, const TransferFunction& transfer_function,
                                              const CameraRays& rays, int width, int height,
                                              const RenderSettings& settings, const WorkControl& control) {
  ConvergedReference result;
  if (exact_reference_supports(settings)) {
    ExactReference exact =
        render_exact_reference(volume, transfer_function, rays, width, height, settings, {}, control);
    result = {std::move(exact.image), "exact", exact.stats.max_bound, exact.stats.rms_bound, 0.0, exact.stats.pieces,
              exact.stats.render_ms};
    return result;
  }
  const RenderSettings converged = converged_settings(volume, settings);
  ReferenceStats stats;
  result.image = render_reference(volume, transfer_function, rays, width, height, converged, &stats, control);
  result.kind = "lattice";
  result.step = converged.step;
  result.work = stats.samples;
  result.render_ms = stats.render_ms;
  return result;
}

}  // namespace strata
