#pragma once
// The viewer's cut into the volume: one clipping plane facing the camera (render.clip's rule,
// core/clipping.hpp), put through the target with C and moved along its normal with + and - or a
// shift-drag. It keeps what lies beyond it, so the half nearer the eye is cut away and the inside
// shows. The scene's own planes stay; the cut is one more, while there is room (kMaxClipPlanes).
// Plain state, one thread.
#include <cstddef>
#include <optional>
#include <string>

#include <strata/core/camera.hpp>
#include <strata/core/clipping.hpp>

namespace strata::viewer {

class CutPlane {
 public:
  // On: the plane through camera.target, its normal from the eye towards the target. Off: removed.
  // False, changing nothing, when the clipping already holds kMaxClipPlanes planes.
  bool toggle(const Camera& camera, Clipping& clip);
  // `distance` world units along the normal: positive cuts deeper (away from the eye). No-op when off.
  void push(double distance, Clipping& clip);
  bool active() const { return index_.has_value(); }
  // For the title: "cut +0.125" (how far past the target), or empty when off.
  std::string describe() const;

 private:
  std::optional<std::size_t> index_;  // in clip.planes
  double depth_ = 0.0;                // past the target, world units
};

}  // namespace strata::viewer
