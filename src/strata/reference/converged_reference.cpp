#include "strata/reference/converged_reference.hpp"

#include "strata/core/errors.hpp"

#include "strata/reference/exact_reference.hpp"
#include "strata/reference/reference_renderer.hpp"

namespace strata {

ReferenceKind parse_reference_kind(const std::string& text, const std::string& name) {
  if (text == "auto") return ReferenceKind::automatic;
  if (text == "exact") return ReferenceKind::exact;
  if (text == "lattice") return ReferenceKind::lattice;
  throw InputError(name + ": '" + text + "' is not a reference kind (auto, exact, lattice)");
}

ConvergedReference render_converged_reference(const Volume& volume, const TransferFunction& transfer_function,
                                              const CameraRays& rays, int width, int height,
                                              const RenderSettings& settings, const WorkControl& control,
                                              ReferenceKind kind) {
  ConvergedReference result;
  const bool exact = exact_reference_supports(settings);
  if (kind == ReferenceKind::exact && !exact)
    throw InputError("the exact reference does not model shading or the cubic filter (use the lattice reference)");
  if (exact && kind != ReferenceKind::lattice) {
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
