#pragma once
// Camera paths for movies (docs/scene.md#camera-paths): keyframes recorded by `strata view` and the
// cameras between them that `strata render --path` renders.
//
// Interpolation is spherical about the target, in the viewer's own terms: each keyframe is a target,
// a distance from it, an orientation (the view direction and up, a unit quaternion) and a zoom (the
// field of view, or an orthographic height). An orbit between two keyframes is then replayed as an
// orbit, a pan as a pan and a zoom as a zoom; interpolating the eye itself would cut a chord through
// the volume (keyframes half a turn apart would pass the eye through the target). Each of the four is
// a uniform Catmull-Rom spline through the keyframes, so the motion has no kink at a keyframe: the
// target in world space, the distance and the zoom in log space (a zoom at a steady rate, never
// through zero), the orientation on the unit quaternions (the same spline built from slerps, Barry and
// Goldman's pyramid). The ends are extended by reflection, so a path of two keyframes is one slerp
// at constant speed. Up is rebuilt from the orientation, so it is unit and orthogonal to the view.
//
// Plain values and functions: any thread. Throws std::invalid_argument for an empty path or a
// parameter outside it (a programming error: files are checked when read, io/camera_path_file.hpp).
#include <optional>
#include <vector>

#include "strata/core/camera.hpp"
#include "strata/core/stereo.hpp"

namespace strata {

struct Keyframe {
  Camera camera;
  StereoSettings stereo;  // the eye separation and convergence are interpolated where a keyframe gives them
};

struct CameraPath {
  std::vector<Keyframe> keyframes;  // at least one, all of one projection
};

// The path at parameter `u` in [0, keyframes - 1]: keyframe k at u = k, bit for bit as given (its up
// as written, not made orthogonal, so that frame and keyframe render the same rays). Between keyframes
// up is unit and orthogonal to the view. Stereo: keyframe 0's mode; the separation and convergence
// are left unset (each frame's own default) when no keyframe gives one, else every keyframe's value
// (its default where it gives none) is interpolated, the convergence in log space.
Keyframe path_at(const CameraPath& path, double u);

// The parameter of frame `frame` of `frames`, spread evenly over the keyframes (not by arc length: a
// keyframe lands on frame k (frames - 1) / (keyframes - 1), and the recorder sets the pace by where
// the keyframes are): frame i at i (keyframes - 1) / (frames - 1); the first and last frames are the
// first and last keyframes exactly. One frame: keyframe 0.
double frame_parameter(int frame, int frames, int keyframes);

// path_at for every frame of a movie of `frames`, at frame_parameter's spacing: O(frames + keyframes)
// (path_at alone looks at every keyframe for their stereo settings).
std::vector<Keyframe> path_frames(const CameraPath& path, int frames);

// The stereo mode every keyframe has, or nothing when they differ (a movie has one layout).
std::optional<StereoMode> path_stereo_mode(const CameraPath& path);

}  // namespace strata
