// Camera paths (core/camera_path.hpp, io/camera_path_file.hpp): the keyframes hit bit for bit, no
// jump at a keyframe, up unit and orthogonal between them, orbits replayed as orbits, and the file's
// strict parsing and exact round trip.
#include <cmath>

#include <gtest/gtest.h>

#include <strata/core/camera_path.hpp>
#include <strata/core/errors.hpp>
#include <strata/io/camera_path_file.hpp>

namespace strata {
namespace {

Keyframe key(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov = 35.0) {
  Keyframe k;
  k.camera.eye = eye;
  k.camera.target = target;
  k.camera.up = up;
  k.camera.fov_y_deg = fov;
  return k;
}

// Four keyframes that orbit, pan, zoom and roll, with an up that is not orthogonal to the view.
CameraPath mixed_path() {
  return {{key({0, -3, 0}, {0, 0, 0}, {0, 0, 1}), key({3, 0, 1}, {0, 0, 0}, {0.1, 0, 1}, 20.0),
           key({3.5, 1, 1}, {0.5, 1, 0}, {0, 0.3, 1}), key({0.2, 2, 6}, {0.5, 1, 0}, {1, 0, 0.2}, 60.0)}};
}

void expect_same_camera(const Camera& a, const Camera& b) {
  EXPECT_EQ(a.eye, b.eye);
  EXPECT_EQ(a.target, b.target);
  EXPECT_EQ(a.up, b.up);
  EXPECT_EQ(a.fov_y_deg, b.fov_y_deg);
  EXPECT_EQ(a.ortho_height, b.ortho_height);
  EXPECT_EQ(a.projection, b.projection);
}

TEST(CameraPath, KeyframesAreHitBitForBit) {
  const CameraPath path = mixed_path();
  for (int k = 0; k < 4; ++k) expect_same_camera(path_at(path, double(k)).camera, path.keyframes[k].camera);
  // Frames spread over the keyframes: 7 frames put keyframe k on frame 2k, exactly.
  for (int k = 0; k < 4; ++k) EXPECT_EQ(frame_parameter(2 * k, 7, 4), double(k));
  EXPECT_EQ(frame_parameter(99, 100, 4), 3.0);
  EXPECT_EQ(frame_parameter(0, 1, 4), 0.0);
}

TEST(CameraPath, FramesAreThePathAtTheirParameters) {
  CameraPath path = mixed_path();
  path.keyframes[2].stereo.convergence = 5.0;
  const std::vector<Keyframe> frames = path_frames(path, 9);
  ASSERT_EQ(frames.size(), 9u);
  for (int i = 0; i < 9; ++i) {
    const Keyframe at = path_at(path, frame_parameter(i, 9, 4));
    expect_same_camera(frames[std::size_t(i)].camera, at.camera);
    EXPECT_EQ(frames[std::size_t(i)].stereo.convergence, at.stereo.convergence);
  }
}

TEST(CameraPath, NoJumpAtAKeyframe) {
  const CameraPath path = mixed_path();
  for (int k = 0; k < 4; ++k) {
    const Camera& at = path.keyframes[k].camera;
    for (double side : {-1.0, 1.0}) {
      const double u = double(k) + side * 1e-7;
      if (u < 0.0 || u > 3.0) continue;
      const Camera near = path_at(path, u).camera;
      EXPECT_NEAR(glm::length(near.eye - at.eye), 0.0, 1e-5) << "keyframe " << k << " side " << side;
      EXPECT_NEAR(glm::length(near.target - at.target), 0.0, 1e-5);
      EXPECT_NEAR(near.fov_y_deg, at.fov_y_deg, 1e-4);
      // Up made orthogonal to the view: the keyframe's own up, less its part along the view.
      const glm::dvec3 forward = glm::normalize(at.target - at.eye);
      const glm::dvec3 up = glm::normalize(at.up - glm::dot(at.up, forward) * forward);
      EXPECT_NEAR(glm::length(near.up - up), 0.0, 1e-5);
    }
  }
}

// Smooth as well as continuous: the eye's velocity on either side of an inner keyframe agrees (the
// spline's shared tangent), and no step between neighbouring frames is far above the mean step.
TEST(CameraPath, VelocityIsContinuousAtInnerKeyframes) {
  const CameraPath path = mixed_path();
  const double h = 1e-5;
  for (int k = 1; k < 3; ++k) {
    const glm::dvec3 before = (path_at(path, k).camera.eye - path_at(path, k - h).camera.eye) / h;
    const glm::dvec3 after = (path_at(path, k + h).camera.eye - path_at(path, k).camera.eye) / h;
    EXPECT_NEAR(glm::length(before - after), 0.0, 1e-3 * glm::length(before)) << "keyframe " << k;
  }
  double largest = 0.0, total = 0.0;
  const int frames = 301;
  glm::dvec3 last = path_at(path, 0.0).camera.eye;
  for (int i = 1; i < frames; ++i) {
    const glm::dvec3 eye = path_at(path, frame_parameter(i, frames, 4)).camera.eye;
    largest = std::max(largest, glm::length(eye - last));
    total += glm::length(eye - last);
    last = eye;
  }
  EXPECT_LT(largest, 4.0 * total / (frames - 1));
}

TEST(CameraPath, UpStaysUnitAndOrthogonal) {
  const CameraPath path = mixed_path();
  for (int i = 1; i < 300; ++i) {
    const double u = frame_parameter(i, 301, 4);
    if (u == std::floor(u)) continue;  // keyframes keep their own up
    const Camera c = path_at(path, u).camera;
    EXPECT_NEAR(glm::length(c.up), 1.0, 1e-12) << "u " << u;
    EXPECT_NEAR(glm::dot(c.up, glm::normalize(c.target - c.eye)), 0.0, 1e-12) << "u " << u;
    EXPECT_TRUE(camera_problem(c).empty()) << camera_problem(c);
  }
}

// Half a turn about the target: the eye stays on the sphere (a chord would pass through the target).
TEST(CameraPath, OrbitsStayOnTheSphere) {
  const CameraPath path{{key({0, -3, 0}, {0, 0, 0}, {0, 0, 1}), key({3, 0, 0}, {0, 0, 0}, {0, 0, 1}),
                         key({0, 3, 0}, {0, 0, 0}, {0, 0, 1})}};
  for (int i = 0; i <= 40; ++i) {
    const Camera c = path_at(path, frame_parameter(i, 41, 3)).camera;
    EXPECT_NEAR(glm::length(c.eye), 3.0, 1e-9);
    EXPECT_NEAR(c.eye.z, 0.0, 1e-9);
  }
  // Two keyframes: one slerp at constant speed, so the middle frame is a quarter turn.
  const CameraPath two{{path.keyframes[0], path.keyframes[2]}};
  const Camera mid = path_at(two, 0.5).camera;
  EXPECT_NEAR(glm::length(mid.eye), 3.0, 1e-9);
  EXPECT_NEAR(std::abs(mid.eye.x), 3.0, 1e-9);
}

TEST(CameraPath, ZoomAndStereoDistancesInterpolate) {
  Keyframe a = key({0, -2, 0}, {0, 0, 0}, {0, 0, 1}), b = key({0, -8, 0}, {0, 0, 0}, {0, 0, 1});
  a.stereo.mode = b.stereo.mode = StereoMode::anaglyph;
  b.stereo.convergence = 4.0;
  const Keyframe mid = path_at(CameraPath{{a, b}}, 0.5);
  EXPECT_NEAR(glm::length(mid.camera.eye), 4.0, 1e-9);  // distances in log space: the geometric mean
  ASSERT_TRUE(mid.stereo.convergence.has_value());      // a's default (2) to b's 4
  EXPECT_NEAR(*mid.stereo.convergence, std::sqrt(8.0), 1e-9);
  EXPECT_FALSE(mid.stereo.eye_separation.has_value());  // no keyframe gives one: the default follows
  EXPECT_EQ(mid.stereo.mode, StereoMode::anaglyph);
  EXPECT_EQ(path_stereo_mode(CameraPath{{a, b}}), StereoMode::anaglyph);
  b.stereo.mode = StereoMode::mono;
  EXPECT_FALSE(path_stereo_mode(CameraPath{{a, b}}).has_value());
}

TEST(CameraPath, OrthographicHeightsInterpolate) {
  Keyframe a = key({0, -2, 0}, {0, 0, 0}, {0, 0, 1}), b = key({2, 0, 0}, {0, 0, 0}, {0, 0, 1});
  a.camera.projection = b.camera.projection = Projection::orthographic;
  a.camera.ortho_height = 1.0;
  b.camera.ortho_height = 4.0;
  const Camera mid = path_at(CameraPath{{a, b}}, 0.5).camera;
  EXPECT_EQ(mid.projection, Projection::orthographic);
  EXPECT_NEAR(mid.ortho_height, 2.0, 1e-12);
}

TEST(CameraPathFile, RoundTripsExactly) {
  CameraPath path = mixed_path();
  path.keyframes[1].stereo.mode = StereoMode::side_by_side;
  path.keyframes[1].stereo.eye_separation = 0.1 / 3.0;
  const CameraPath read = parse_camera_path(camera_path_text(path), "path.json");
  ASSERT_EQ(read.keyframes.size(), path.keyframes.size());
  for (std::size_t k = 0; k < path.keyframes.size(); ++k)
    expect_same_camera(read.keyframes[k].camera, path.keyframes[k].camera);
  EXPECT_EQ(read.keyframes[1].stereo.mode, StereoMode::side_by_side);
  EXPECT_EQ(read.keyframes[1].stereo.eye_separation, 0.1 / 3.0);
  EXPECT_FALSE(read.keyframes[0].stereo.convergence.has_value());
}

void expect_refused(const std::string& text, const std::string& message) {
  try {
    parse_camera_path(text, "path.json");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(CameraPathFile, BadFilesNameTheKey) {
  const std::string cam = R"({"camera": {"eye": [0, -3, 0]}})";
  expect_refused("{", "path.json: invalid JSON: [json.exception.parse_error.101] parse error at line 1, column 2: "
                      "syntax error while parsing object key - unexpected end of input; expected string literal");
  expect_refused("[]", "path.json: expected a JSON object, got array");
  expect_refused("{}", "path.json: keyframes: missing (required)");
  expect_refused(R"({"keyframes": []})",
                 "path.json: keyframes: no keyframes; a path needs at least one (one is a still)");
  expect_refused(R"({"keyframes": [], "frames": 3})", "path.json: frames: unknown key");
  expect_refused(R"({"keyframes": [{"camera": {"eye": [0, 0]}}]})",
                 "path.json: keyframes[0].camera.eye: expected [x, y, z], three numbers");
  expect_refused(R"({"keyframes": [)" + cam + R"(, {"camera": {"fovy": 3}}]})",
                 "path.json: keyframes[1].camera.fovy: unknown key");
  expect_refused(R"({"keyframes": [{"camera": {"eye": [0, 0, 0]}}]})",
                 "path.json: keyframes[0].camera: eye and target are the same point");
  expect_refused(R"({"keyframes": [{"stereo": {}}]})", "path.json: keyframes[0].camera: missing (required)");
  expect_refused(R"({"keyframes": [)" + cam + R"(, {"camera": {"projection": "orthographic"}}]})",
                 "path.json: keyframes[1].camera.projection: differs from keyframes[0]'s; a path keeps one projection");
  expect_refused(R"({"keyframes": [{"camera": {}, "stereo": {"mode": "sideways"}}]})",
                 "path.json: keyframes[0].stereo.mode: unknown stereo mode 'sideways' (mono, separate, side-by-side, "
                 "top-bottom, anaglyph, multiview)");
  expect_refused(R"({"keyframes": [{"camera": {"projection": "orthographic"}, "stereo": {"mode": "anaglyph"}}]})",
                 "path.json: keyframes[0].stereo.mode: stereo needs a perspective camera");
  expect_refused(R"({"keyframes": [{"camera": {}, "camera": {}}]})",
                 "path.json: keyframes[0].camera: appears twice in one object");
}

}  // namespace
}  // namespace strata
