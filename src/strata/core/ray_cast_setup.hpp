#pragma once
// What the ray caster's shader is given for one view of one brick: rays, lattice, the brick's boxes,
// value mapping and limits. The CPU reference takes the same numbers so that both walk one lattice.
#include <span>
#include <string>

#include "strata/core/camera.hpp"
#include "strata/core/partial_image.hpp"
#include "strata/shaders/ray_cast_params.h"
#include "strata/core/scene.hpp"
#include "strata/core/volume.hpp"

namespace strata {

// Texels in the GPU transfer-function table, interpolated linearly in the shader. That reproduces
// the piecewise-linear function exactly where its breakpoints fall on texels, and within
// slope_change * h / 4 elsewhere (h = 1 / (n - 1)): a kink between texels is cut off across one
// texel. For a narrow feature (the CT head's bone threshold is 0.0023 wide in v) that cut is most of
// the error at a fine step: with 4096 texels the GPU differed from the reference on its own lattice
// by RMSE 8.4e-4, above a 1e-3 budget's share; with 16384, 3.8e-5. So the table resolves the
// transfer function's narrowest interval with kTableTexelsPerInterval texels: the smallest power of
// two from kMinTransferTableSize to kMaxTransferTableSize that does. Smooth transfer functions keep
// 4096 (their images are unchanged); every device of a render takes the same size (the size is a
// function of the transfer function alone), so N devices still equal one.
inline constexpr int kMinTransferTableSize = 4096;
// Vulkan guarantees 1D images of 4096 texels only, but lavapipe and desktop GPUs take 16384;
// TransferTables checks the device's limit.
inline constexpr int kMaxTransferTableSize = 16384;
inline constexpr int kTableTexelsPerInterval = 32;
int transfer_table_size(const TransferFunction& transfer_function);

// The part of a volume one dispatch works on. Voxel ranges are [lo, hi) in index space.
struct BrickRegion {
  glm::ivec3 voxels_lo{0}, voxels_hi{0};      // the brick itself
  glm::ivec3 resident_lo{0}, resident_hi{0};  // what the device holds: the brick plus ghost layers
};

// Ghost layers a brick keeps at least (sample_reach may ask for more). Trilinear samples need 1;
// central-difference gradients (shading) or the cubic B-spline read one voxel further, 2.
inline constexpr int kGhostLayers = 2;

// How far beyond a brick's box, in voxels along any axis, the ray caster reads the volume for the
// samples the brick owns under `settings`. `values` decides whether a sample has sigma > 0: the
// trilinear cell that straddles a face (1), the cubic B-spline's one voxel more, and with
// pre-integration the segment ends, up to half a step past the owned lattice point. `ghosts` is what
// the brick must hold for every fetch to filter as on the whole volume: `values`, plus one for
// shading's one-voxel gradient offsets, and never below kGhostLayers. A brick with fewer ghosts
// renders another image than one device does; one judged empty on fewer values can skip samples
// that are not empty.
struct SampleReach {
  int values = 1;
  int ghosts = kGhostLayers;
  bool operator==(const SampleReach&) const = default;
};
SampleReach sample_reach(const RenderSettings& settings, glm::dvec3 spacing);

// The whole volume as one brick (no ghosts needed: clamp to edge is the volume's own boundary rule).
BrickRegion whole_volume_region(const Volume& volume);
// A brick [lo, hi) with `ghost` layers of neighbouring voxels, clamped to the volume. One layer is
// what trilinear filtering needs at a face; a filter reaching r voxels beyond the sample's cell
// (tricubic B-spline: 2; central-difference gradients of trilinear samples: 2) needs r.
BrickRegion brick_region(const Volume& volume, glm::ivec3 lo, glm::ivec3 hi, int ghost = kGhostLayers);
// The brick's world box: its voxels' cells.
std::pair<glm::dvec3, glm::dvec3> world_box(const Volume& volume, glm::ivec3 lo, glm::ivec3 hi);

// Whether `clip` removes every sample the brick [lo, hi) of `volume` could own: box_clipped_away
// with a margin of half the largest spacing, far beyond the float rounding of a sample's point, so
// a brick so judged is transparent in every view (render/brick_layout.hpp, the composite order).
bool brick_clipped_away(const Clipping& clip, const Volume& volume, glm::ivec3 lo, glm::ivec3 hi);

// What is wrong with `step` for rays from `rays` through `volume`'s box, or empty: lattice indices
// are floats in the shader (k = t / step is exact below 2^24), and a ray takes at most
// STRATA_MAX_SAMPLES_PER_RAY samples. The text starts with the step: "1e-09 is too small for ...".
std::string lattice_range_problem(const Volume& volume, const CameraRays& rays, double step);

// The rays, lattice and mapping the shader needs for `region`, rendering the pixels of `footprint`.
// Throws InputError "render.step: ..." when lattice_range_problem finds one.
shared::RayCastParams make_ray_cast_params(const Volume& volume, const BrickRegion& region, const CameraRays& rays,
                                           int width, int height, Rect footprint, const RenderSettings& settings);
// Both eyes of a stereo pair (or one eye) in one dispatch: eyes and footprints have 1 or 2 entries.
// Eye 1's pixels are stored below eye 0's in the output image, from row footprints[0].height.
shared::RayCastParams make_ray_cast_params(const Volume& volume, const BrickRegion& region,
                                           std::span<const CameraRays> eyes, int width, int height,
                                           std::span<const Rect> footprints, const RenderSettings& settings);
// The crop box and planes of `clip` into `p` (its volume's box as the crop box when there is none,
// unused planes that keep every ray). Throws InputError with clipping_problem's text.
void set_clipping(shared::RayCastParams& p, const Volume& volume, const Clipping& clip);
// The smallest step make_ray_cast_params accepts for `rays` on `volume` (smaller ones throw): lattice
// indices stay below 2^24 at the box's farthest point from any ray origin, and a ray through the box
// takes at most STRATA_MAX_SAMPLES_PER_RAY samples. The viewer clamps its step keys to it.
double smallest_step(const Volume& volume, const CameraRays& rays);
// What turns differences of normalized values one voxel either side into the gradient that
// shade_blinn_phong takes (shading.h): value per world unit, divided by epsilon = 1e-3 normalized
// value per voxel of the finest spacing; per axis, finest / (2e-3 spacing). In those units the
// gradient's size no longer depends on the spacing, so no spacing overflows or underflows it in float.
// Capped at 1e30 / value scale, so the GPU's scale of raw texel differences is a float; where the cap
// applies the gradient is beyond shade_blinn_phong's clamp anyway.
glm::dvec3 shading_gradient_scale(const Volume& volume);
// Adaptive sampling (partition/sample_levels.hpp): levels 0 .. kMaxSampleLevel.
inline constexpr int kMaxSampleLevel = 3;
// settings.max_level capped so a segment reaches at most half a macro cell past its sample:
// 2^(L-1) step <= STRATA_MACRO_CELL_SIZE / 2 finest spacings. 0 when adaptive sampling is off.
int effective_max_level(const RenderSettings& settings, glm::dvec3 spacing);
// What is wrong with the adaptive settings, or empty: max_level in [0, 3], a finite tolerance > 0,
// and no pre-integration with it. make_ray_cast_params throws InputError with this text.
std::string adaptive_settings_problem(const RenderSettings& settings);
// Early-termination depth -ln(T) for a transmittance threshold; 0 disables termination.
double termination_depth(double ert_transmittance);

}  // namespace strata
