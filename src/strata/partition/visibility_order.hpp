#pragma once
// Visibility order of a BrickPartition's bricks, for compositing their partial images front to back
// with `over` (over.hpp). Read off the kd-tree, never sorted by distance to brick centres: centre
// distance is not a visibility order for boxes of different sizes.
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "strata/partition/brick_partition.hpp"
#include "strata/core/camera.hpp"
#include "strata/core/volume.hpp"

namespace strata {

// Brick ids (all of them, empty ones included) such that for any two bricks A before B, no ray
// leaving `eye` has a sample of B before a sample of A. At each split plane (world coordinate
// box_lo[axis] + split * spacing[axis], the bricks' shared face) the child on the eye's side comes
// first: a ray crosses a plane at most once, so it can only go from the eye's side to the other.
// Samples on a plane belong to the upper child ([split, hi)), as the ray caster's half-open
// ownership gives them, so an eye on the plane (compared in float, as the ray caster does) puts the
// upper child first: along every ray the samples whose float position rounds onto the plane (the one
// at the eye itself, when the eye is inside the volume) come before those below it. Valid for any eye, inside or outside
// the volume, and for any camera whose rays all start at eye (perspective, and each eye of an
// off-axis stereo pair).
std::vector<int> front_to_back(const BrickPartition& partition, const Volume& volume, glm::dvec3 eye);

// The same for parallel rays along view_direction (need not be normalized): at each split the child
// facing against the direction comes first, the lower child when view_direction[axis] > 0. A zero
// component puts the lower child first; rays parallel to a plane never cross it, so either is right.
std::vector<int> front_to_back_orthographic(const BrickPartition& partition, glm::dvec3 view_direction);

// The order for a scene camera: from its eye, or along its view direction when orthographic.
std::vector<int> visibility_order(const BrickPartition& partition, const Volume& volume, const Camera& camera);

// A brick's place in the kd-tree, from the root down: at each split its axis, the plane's world
// coordinate and whether the brick lies on the lower side. Enough to order partial images that come
// from other processes or files without the tree itself (strata composite).
struct KdStep {
  int axis = 0;
  double plane = 0.0;
  bool lower = true;
  bool operator==(const KdStep&) const = default;
};
using KdPath = std::vector<KdStep>;

// Indexed by brick id.
std::vector<KdPath> kd_paths(const BrickPartition& partition, const Volume& volume);
// "x<0.25/y>-0.125": axis, '<' for the lower side or '>' for the upper, and the plane, printed so
// that it reads back to the same double. The root brick of an unsplit volume has the path "".
std::string to_string(const KdPath& path);
// Throws std::invalid_argument naming the problem.
KdPath parse_kd_path(const std::string& text);

// The same visibility rule as front_to_back and front_to_back_orthographic, applied to paths: the
// positions of `paths` sorted nearest first. The paths must come from one tree.
std::vector<int> order_by_kd_path(const std::vector<KdPath>& paths, const Camera& camera);

}  // namespace strata
