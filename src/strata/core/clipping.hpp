#pragma once
// Cutting into the volume: a crop box and up to kMaxClipPlanes clipping planes (render.crop,
// render.clip; docs/scene.md). The visible region is the volume's box intersected with the crop box
// and with each plane's visible half-space {x : dot(normal, x) >= offset}: the normal points into what
// stays. The region is convex, so it narrows each ray's [t_enter, t_exit] to one interval; the ray
// caster and both CPU references clip with the one rule of shaders/rays.h (clip_to_half_space,
// clip_to_slab), and the sample lattice is the unclipped one (docs/optics.md, "Clipping").
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace strata {

inline constexpr int kMaxClipPlanes = 6;  // STRATA_MAX_CLIP_PLANES in ray_cast_params.h

// The half-space dot(normal, x) >= offset is visible (world coordinates). The normal need not be of
// unit length: unit_plane divides both by its length, which leaves the half-space as it is.
struct ClipPlane {
  glm::dvec3 normal{0.0, 0.0, 1.0};
  double offset = 0.0;
  bool operator==(const ClipPlane&) const = default;
};

struct CropBox {
  glm::dvec3 lo{0.0}, hi{0.0};  // world coordinates, lo < hi on every axis
  bool operator==(const CropBox&) const = default;
};

struct Clipping {
  std::optional<CropBox> crop;
  std::vector<ClipPlane> planes;  // at most kMaxClipPlanes
  // Whether anything is cut: without it the ray caster runs its pipeline without clipping code.
  bool active() const { return crop.has_value() || !planes.empty(); }
  bool operator==(const Clipping&) const = default;
};

// What is wrong with the clipping, or empty: "render.crop: ..." (a corner not finite, or min not below
// max on some axis) or "render.clip: ..." (more than kMaxClipPlanes planes, a normal zero or not
// finite, an offset not finite). make_ray_cast_params throws InputError with this text.
std::string clipping_problem(const Clipping& clipping);

// The plane with a unit normal: (normal / |normal|, offset / |normal|), the same half-space. The GPU
// and the references take the planes in this form.
ClipPlane unit_plane(const ClipPlane& plane);

// Whether the clipping leaves no point of the box [lo, hi] padded by `margin` on every side visible: it
// lies outside the crop box, or wholly on the cut side of one plane. Conservative (a box cut only by
// two planes together is kept); a brick so judged owns no sample.
bool box_clipped_away(const Clipping& clipping, glm::dvec3 lo, glm::dvec3 hi, double margin);

// The CPU references' clipping, in double: narrows [t_enter, t_exit] (the ray o + t d, as the volume's
// box left it) with shaders/rays.h's rule, the crop box first and then each plane in unit form, as the
// ray caster does in float. False when nothing of the ray is left.
bool clip_ray(const Clipping& clipping, glm::dvec3 o, glm::dvec3 d, double& t_enter, double& t_exit);

}  // namespace strata
