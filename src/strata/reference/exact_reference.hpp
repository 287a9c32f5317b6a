#pragma once
// The exact reference: the continuous emission-absorption integral of docs/optics.md, with no sample
// lattice, computed to within an error bound it states per pixel.
//
// Along a ray, C = integral of c(v(t)) sigma(v(t)) T(t) dt, T(t) = exp(-integral of sigma), alpha =
// 1 - T(t_exit), premultiplied; v is the trilinear interpolation of the normalized voxels, clamped to
// the edge (sample_trilinear). render_reference's lattice approximates this same integral by the
// midpoint rule (weight T_before * (1 - exp(-sigma step)), emission the sample's colour); this one
// splits each ray where the integrand stops being smooth and integrates each smooth piece:
//   - at every plane where the trilinear field changes cell (voxel-centre planes g_a = integer, the
//     clamp planes g_a = 0 and dims_a - 1 included), so v(t) is one cubic polynomial on each piece;
//   - at every t where that cubic crosses a transfer-function control value (and 0 and 1), found by
//     isolating the roots in the cubic's monotone intervals and bracketed Newton to double precision,
//     so sigma and the colour are polynomials in t on each sub-piece;
//   - the optical depth of a sub-piece is then closed form, and so is the emission of a constant
//     colour; a varying colour's remaining term is integrated by adaptive Gauss-Kronrod 7-15.
//
// The per-pixel bound, on every channel's absolute error of the float pixel returned, is the sum of
// (a) |K15 - G7| of every accepted quadrature panel, times the transmittance in front of it (the
//     Gauss rule's error estimate, used for the more accurate Kronrod result: conservative on smooth
//     integrands, which the splitting guarantees, but an estimate, not a proof);
// (b) the tail once the transmittance falls below stop_transmittance: T * the largest colour for RGB,
//     T for alpha;
// (c) a rounding allowance: the float pixel's rounding, a few ulps per sub-piece of the accumulated
//     sums, and the effect of the field's double rounding on sigma and colour through the transfer
//     function's slopes.
//
// Work per ray: at most sum(dims) + 3 pieces (cell crossings), each split at most 3 * (control points
// + 2) times (three monotone intervals of a cubic, each crossing each break value once), and each
// sub-piece of varying colour integrated with at most 2^max_depth panels.
//
// Supported: the trilinear filter, unshaded, any voxel type, any transfer function. Not supported:
// gradient shading (the emission then depends on the gradient, not on v alone) and the cubic filter;
// exact_reference_supports says which, and callers fall back to the point-sampled converged
// reference (render_reference with converged_settings) there. The step, pre-integration and the
// early-termination threshold of RenderSettings do not apply: both the step and pre-integration
// approximate this integral, and the exact reference integrates until its own stop_transmittance.
#include <cstdint>
#include <vector>

#include "strata/core/camera.hpp"
#include "strata/core/image.hpp"
#include "strata/core/progress.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"

namespace strata {

struct ExactReferenceOptions {
  // The quadrature's budget per ray, relative to max(1, the largest colour of the transfer function):
  // panels are refined until their error estimates, weighted by transmittance, sum to about this.
  double tolerance = 1e-10;
  // Integrate until the transmittance is below this; the rest is bounded (b above), not integrated.
  double stop_transmittance = 1e-12;
  // Bisections of one sub-piece at most: 2^max_depth panels. A panel that has not met its share of
  // the budget by then still counts its estimate in the bound.
  int max_depth = 16;
  // The crop box and clipping planes (core/clipping.hpp): the integral runs over the ray's one interval
  // inside the visible region. render_exact_reference takes the settings' clipping instead.
  Clipping clip;
};

struct ExactRay {
  glm::dvec4 rgba{0.0};  // premultiplied, double
  double bound = 0.0;    // on every channel's absolute error of rgba (before float rounding)
  uint64_t pieces = 0;   // sub-pieces integrated
  uint64_t panels = 0;   // quadrature panels evaluated
};

struct ExactReferenceStats {
  double max_bound = 0.0;
  double rms_bound = 0.0;
  uint64_t pieces = 0;
  uint64_t panels = 0;
  double render_ms = 0.0;
};

struct ExactReference {
  Image image;                // float premultiplied RGBA, as render_reference returns
  std::vector<double> bound;  // width * height, row-major: each pixel's bound (float rounding included)
  ExactReferenceStats stats;
};

// Whether render_exact_reference models `settings`: the trilinear filter without shading.
bool exact_reference_supports(const RenderSettings& settings);

// One ray, in double. For tests and for callers that need a few rays only.
ExactRay integrate_exact_ray(const Volume& volume, const TransferFunction& transfer_function, const Ray& ray,
                             const ExactReferenceOptions& options = {});

// Every pixel. Rows are shared among the host's threads; control.progress hears of them as they
// finish ("exact reference rows"), and control.cancel stops the render within a row per thread (it
// throws Cancelled). Throws std::invalid_argument when !exact_reference_supports(settings).
ExactReference render_exact_reference(const Volume& volume, const TransferFunction& transfer_function,
                                      const CameraRays& rays, int width, int height, const RenderSettings& settings,
                                      const ExactReferenceOptions& options = {}, const WorkControl& control = {});

}  // namespace strata
