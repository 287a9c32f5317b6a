#include "strata/core/camera_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

namespace strata {
namespace {

// A keyframe in the terms it is interpolated in (camera_path.hpp).
struct Pose {
  glm::dvec3 target;
  double log_distance;
  glm::dquat orientation;  // camera to world: -z looks along the view, +y is up
  double log_zoom;         // log tan(fov / 2), or log of the orthographic height
  double log_convergence;  // stereo: used only when some keyframe gives one
  double eye_separation;
};

// The great-circle point a fraction `w` of the way from `a` to `b`, the short way round; `w` may lie
// outside [0, 1] (the spline's first level extrapolates). Nearly equal rotations are mixed linearly:
// there the sines' ratio is 0/0 in floating point, and the chord is the arc.
glm::dquat slerp(const glm::dquat& a, glm::dquat b, double w) {
  double cosine = glm::dot(a, b);
  if (cosine < 0.0) {
    b = -b;
    cosine = -cosine;
  }
  const double angle = std::acos(std::min(cosine, 1.0));
  if (angle < 1e-6) return glm::normalize(a * (1.0 - w) + b * w);
  const double sine = std::sin(angle);
  return glm::normalize(a * (std::sin((1.0 - w) * angle) / sine) + b * (std::sin(w * angle) / sine));
}

template <typename T>
T mix_linear(const T& a, const T& b, double w) {
  return a + (b - a) * w;
}

// Uniform Catmull-Rom between p1 (s = 0) and p2 (s = 1), as Barry and Goldman's pyramid of mixes:
// with linear mixes it is the usual cubic; with slerps the same construction on the sphere, which
// passes through the keyframes with a tangent shared by the two segments that meet there.
template <typename T, typename Mix>
T catmull_rom(const T& p0, const T& p1, const T& p2, const T& p3, double s, Mix mix) {
  const T a1 = mix(p0, p1, s + 1.0), a2 = mix(p1, p2, s), a3 = mix(p2, p3, s - 1.0);
  const T b1 = mix(a1, a2, (s + 1.0) / 2.0), b2 = mix(a2, a3, s / 2.0);
  return mix(b1, b2, s);
}

glm::dquat orientation_of(const Camera& camera) {
  const glm::dvec3 forward = glm::normalize(camera.target - camera.eye);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::normalize(camera.up)));
  const glm::dvec3 up = glm::cross(right, forward);
  return glm::normalize(glm::quat_cast(glm::dmat3(right, up, -forward)));
}

double zoom_of(const Camera& camera) {
  if (camera.projection == Projection::orthographic) return std::log(camera.ortho_height);
  return std::log(std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180.0));
}

Pose pose_of(const Keyframe& key) {
  const double distance = glm::length(key.camera.target - key.camera.eye);
  const double convergence = key.stereo.convergence.value_or(distance);
  return {key.camera.target, std::log(distance), orientation_of(key.camera), zoom_of(key.camera),
          std::log(convergence), key.stereo.eye_separation.value_or(convergence * kDefaultSeparationRatio)};
}

// Pose `i` of the keyframes extended by one at each end, reflected (p[-1] = 2 p[0] - p[1]) so that
// the end segments keep their speed. Only the four a segment needs are made: a frame costs the same
// on a path of 2 keyframes or 100 000.
Pose padded_pose(const CameraPath& path, int i) {
  const int keys = int(path.keyframes.size());
  auto reflect = [](const Pose& end, const Pose& next) {
    return Pose{mix_linear(next.target, end.target, 2.0), mix_linear(next.log_distance, end.log_distance, 2.0),
                slerp(next.orientation, end.orientation, 2.0), mix_linear(next.log_zoom, end.log_zoom, 2.0),
                mix_linear(next.log_convergence, end.log_convergence, 2.0),
                mix_linear(next.eye_separation, end.eye_separation, 2.0)};
  };
  if (i < 0) return reflect(pose_of(path.keyframes[0]), pose_of(path.keyframes[1]));
  if (i >= keys) return reflect(pose_of(path.keyframes[keys - 1]), pose_of(path.keyframes[keys - 2]));
  return pose_of(path.keyframes[std::size_t(i)]);
}

// Between keyframes k (s = 0) and k + 1 (s = 1). The four orientations are put on one side of the
// sphere (q and -q are the same rotation), so that every slerp of the pyramid goes the short way.
Pose pose_between(const CameraPath& path, int k, double s) {
  Pose p[4];
  for (int j = 0; j < 4; ++j) {
    p[j] = padded_pose(path, k - 1 + j);
    if (j > 0 && glm::dot(p[j - 1].orientation, p[j].orientation) < 0.0) p[j].orientation = -p[j].orientation;
  }
  auto linear = [](const auto& a, const auto& b, double w) { return mix_linear(a, b, w); };
  auto spline = [&](auto member) {
    return catmull_rom(p[0].*member, p[1].*member, p[2].*member, p[3].*member, s, linear);
  };
  return {spline(&Pose::target), spline(&Pose::log_distance),
          catmull_rom(p[0].orientation, p[1].orientation, p[2].orientation, p[3].orientation, s, slerp),
          spline(&Pose::log_zoom), spline(&Pose::log_convergence), spline(&Pose::eye_separation)};
}

bool gives_stereo_distances(const CameraPath& path, bool separation) {
  return std::any_of(path.keyframes.begin(), path.keyframes.end(), [&](const Keyframe& key) {
    return separation ? key.stereo.eye_separation.has_value() : key.stereo.convergence.has_value();
  });
}

// Which stereo distances the path interpolates (camera_path.hpp): those some keyframe gives.
struct StereoGiven {
  bool convergence = false, eye_separation = false;
};

StereoGiven stereo_given(const CameraPath& path) {
  return {gives_stereo_distances(path, false), gives_stereo_distances(path, true)};
}

Keyframe keyframe_of(const Pose& pose, const CameraPath& path, StereoGiven given) {
  const Keyframe& first = path.keyframes.front();
  Keyframe key;
  key.camera.projection = first.camera.projection;
  key.camera.target = pose.target;
  const glm::dvec3 forward = pose.orientation * glm::dvec3(0.0, 0.0, -1.0);
  key.camera.eye = pose.target - forward * std::exp(pose.log_distance);
  key.camera.up = glm::normalize(pose.orientation * glm::dvec3(0.0, 1.0, 0.0));
  if (key.camera.projection == Projection::orthographic)
    key.camera.ortho_height = std::exp(pose.log_zoom);
  else
    key.camera.fov_y_deg = 2.0 * std::atan(std::exp(pose.log_zoom)) * 180.0 / std::numbers::pi;
  key.stereo.mode = first.stereo.mode;
  if (given.convergence) key.stereo.convergence = std::exp(pose.log_convergence);
  // A spline through non-negative values can dip below zero between them; no separation is the floor.
  if (given.eye_separation) key.stereo.eye_separation = std::max(0.0, pose.eye_separation);
  return key;
}

Keyframe path_at(const CameraPath& path, double u, StereoGiven given) {
  const std::size_t keys = path.keyframes.size();
  if (keys == 0) throw std::invalid_argument("path_at: the path has no keyframes");
  if (!(u >= 0.0 && u <= double(keys - 1))) throw std::invalid_argument("path_at: u outside the path");
  const std::size_t k = std::min(std::size_t(u), keys - 1);
  const double s = u - double(k);
  if (s == 0.0) {  // on a keyframe: itself, in the path's one stereo mode
    Keyframe key = path.keyframes[k];
    key.stereo.mode = path.keyframes.front().stereo.mode;
    return key;
  }
  return keyframe_of(pose_between(path, int(k), s), path, given);
}

}  // namespace

Keyframe path_at(const CameraPath& path, double u) { return path_at(path, u, stereo_given(path)); }

std::vector<Keyframe> path_frames(const CameraPath& path, int frames) {
  const StereoGiven given = stereo_given(path);
  std::vector<Keyframe> keys;
  keys.reserve(std::size_t(std::max(frames, 0)));
  for (int i = 0; i < frames; ++i)
    keys.push_back(path_at(path, frame_parameter(i, frames, int(path.keyframes.size())), given));
  return keys;
}

double frame_parameter(int frame, int frames, int keyframes) {
  if (frames <= 1) return 0.0;
  // Integers times integers are exact in a double, so the last frame is exactly keyframes - 1.
  return double(frame) * double(keyframes - 1) / double(frames - 1);
}

std::optional<StereoMode> path_stereo_mode(const CameraPath& path) {
  if (path.keyframes.empty()) return std::nullopt;
  const StereoMode mode = path.keyframes.front().stereo.mode;
  for (const Keyframe& key : path.keyframes)
    if (key.stereo.mode != mode) return std::nullopt;
  return mode;
}

}  // namespace strata
