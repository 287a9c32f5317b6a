#pragma once
// The converged reference, the one every error in Strata is measured against (bench sweep, the
// tolerance pilot, the tests): the exact reference where it models the settings
// (exact_reference_supports: the trilinear filter, unshaded), else the point-sampled reference on
// its converged lattice (converged_settings). One rule, so that every caller means the same truth.
// Plain functions: any thread; as render_exact_reference and render_reference for progress, cancel and
// what they throw.
#include <cstdint>
#include <string>

#include "strata/core/camera.hpp"
#include "strata/core/image.hpp"
#include "strata/core/progress.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"

namespace strata {

struct ConvergedReference {
  Image image;
  std::string kind;        // "exact" or "lattice"
  double max_bound = 0.0;  // exact: the largest per-pixel error bound; lattice: 0 (it states none)
  double rms_bound = 0.0;  // exact: the RMS of the per-pixel bounds
  double step = 0.0;       // lattice: its step; exact: 0 (no lattice)
  std::uint64_t work = 0;  // exact: sub-pieces integrated; lattice: samples
  double render_ms = 0.0;
};

// Which reference: the rule above (automatic), or one of the two forced, for cross-checks: the
// point-sampled reference where the exact one would serve too, or the exact one (InputError where it
// does not model the settings).
enum class ReferenceKind { automatic, exact, lattice };
// "auto", "exact" or "lattice"; throws InputError "<name>: ..." for another.
ReferenceKind parse_reference_kind(const std::string& text, const std::string& name);

ConvergedReference render_converged_reference(const Volume& volume, const TransferFunction& transfer_function,
                                              const CameraRays& rays, int width, int height,
                                              const RenderSettings& settings, const WorkControl& control = {},
                                              ReferenceKind kind = ReferenceKind::automatic);

}  // namespace strata
