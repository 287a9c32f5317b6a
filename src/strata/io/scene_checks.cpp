#include "strata/io/scene_checks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "strata/core/number_text.hpp"
#include "strata/core/ray_cast_setup.hpp"

namespace strata {

namespace {

// Neighbouring pixels must be this many float steps apart (a float step is 2^-23 of the coordinate or
// less): fewer, and rays of different pixels coincide, which shows as a blank or blocky image.
constexpr double kMinPixelRatio = 1.0 / double(1 << 21);

double largest_component(glm::dvec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

class Checker {
 public:
  Checker(const Scene& scene, const DeclaredVolume& volume, const SettingNames& names)
      : scene_(scene), volume_(volume), names_(names) {}

  void run() {
    check_camera();
    check_volume();
    check_pixels();
    check_stereo();
    check_render();
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw InputError(names_(key) + ": " + problem);
  }
  void check_coordinates(const std::string& key, glm::dvec3 v) const {
    if (largest_component(v) > kMaxWorldCoordinate)
      fail(key, vector_text(v) + " is beyond +-" + number_text(kMaxWorldCoordinate) +
                    " world units, more than the ray caster's float arithmetic holds");
  }
  void check_length(const std::string& key, double x, bool zero_allowed = false) const {
    if (!std::isfinite(x) || x > kMaxWorldCoordinate || (zero_allowed ? x < 0.0 : !(x > 0.0)))
      fail(key, number_text(x) + " is not a finite length in " + (zero_allowed ? "[0, " : "(0, ") +
                    number_text(kMaxWorldCoordinate) + "]");
    if (x != 0.0 && x < kMinWorldLength)
      fail(key, number_text(x) + " is below " + number_text(kMinWorldLength) +
                    " world units, less than the ray caster's float arithmetic holds");
  }

  void check_camera() const {
    const Camera& camera = scene_.camera;
    check_coordinates("camera.eye", camera.eye);
    check_coordinates("camera.target", camera.target);
    if (std::string problem = camera_problem(camera); !problem.empty()) {
      std::size_t colon = problem.find(": ");
      fail(problem.substr(0, colon), problem.substr(colon + 2));
    }
    if (camera.projection == Projection::orthographic) check_length("camera.height", camera.ortho_height);
  }

  void check_volume() const {
    std::string key = volume_.spacing_from_file ? "" : "spacing";
    for (int a = 0; a < 3; ++a) {
      double s = volume_.spacing[a], extent = s * volume_.dims[a];
      if (!std::isfinite(s) || s < kMinWorldLength || extent > kMaxWorldCoordinate) {
        std::string problem = "spacing " + vector_text(volume_.spacing) + " makes the volume " +
                              vector_text(volume_.description().extent()) + " world units across; each spacing " +
                              "must be at least " + number_text(kMinWorldLength) + " and each extent at most " +
                              number_text(kMaxWorldCoordinate) + ", what the ray caster's float arithmetic holds";
        if (key.empty()) throw InputError(volume_.name + ": " + problem);
        fail(key, problem.substr(problem.find(' ') + 1));
      }
    }
  }

  // Rays of neighbouring pixels must differ in float: by direction (perspective) or origin
  // (orthographic, where float resolution falls with the distance of the coordinates from 0).
  void check_pixels() const {
    const Camera& camera = scene_.camera;
    const double rows = double(scene_.height);
    if (camera.projection == Projection::perspective) {
      double pixel = 2.0 * std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180.0) / rows;
      if (pixel < kMinPixelRatio)
        fail("camera.fov_y_deg", number_text(camera.fov_y_deg) + " degrees over " + number_text(rows) +
                                     " rows gives pixels " + number_text(pixel) + " apart, finer than float ray " +
                                     "directions resolve (at least " + number_text(kMinPixelRatio) + ")");
      return;
    }
    double reach = std::max({largest_component(camera.eye), largest_component(camera.target),
                             largest_component(volume_.description().box_hi())});
    double pixel = camera.ortho_height / rows, least = reach * kMinPixelRatio;
    if (pixel < least)
      fail("camera.height", number_text(camera.ortho_height) + " over " + number_text(rows) + " rows gives pixels of " +
                                number_text(pixel) + " world units, finer than float coordinates resolve this far " +
                                "from the origin (at least " + number_text(least) + " for coordinates up to " +
                                number_text(reach) + ")");
  }

  void check_stereo() const {
    const StereoSettings& stereo = scene_.stereo;
    if (stereo.mode == StereoMode::mono) return;
    if (stereo.eye_separation) check_length("stereo.eye_separation", *stereo.eye_separation, true);
    if (stereo.convergence) check_length("stereo.convergence", *stereo.convergence);
  }

  std::vector<CameraRays> eyes() const {
    if (scene_.stereo.mode == StereoMode::mono) return {camera_rays(scene_.camera, scene_.width, scene_.height)};
    StereoPair pair = stereo_pair(scene_.camera, scene_.width, scene_.height, scene_.stereo);
    return {pair.left, pair.right};
  }

  void check_render() const {
    const RenderSettings& render = scene_.render;
    double ert = render.ert_transmittance;
    if (!(ert >= 0.0 && ert < 1.0)) fail("render.ert_transmittance", number_text(ert) + " is not in [0, 1)");
    check_length("render.step", render.step);
    check_clipping();
    Volume box = volume_.description();
    for (const CameraRays& rays : eyes())
      if (std::string problem = lattice_range_problem(box, rays, render.step); !problem.empty()) {
        fail("render.step", problem + "; use a larger step or a nearer eye (camera.eye " +
                                vector_text(scene_.camera.eye) + ")");
      }
  }

  void check_clipping() const {
    const Clipping& clip = scene_.render.clip;
    if (std::string problem = clipping_problem(clip); !problem.empty()) {
      std::size_t colon = problem.find(": ");
      fail(problem.substr(0, colon), problem.substr(colon + 2));
    }
    if (clip.crop) {
      check_coordinates("render.crop", clip.crop->lo);
      check_coordinates("render.crop", clip.crop->hi);
    }
    for (const ClipPlane& plane : clip.planes)
      if (std::abs(plane.offset) > kMaxWorldCoordinate * glm::length(plane.normal))
        fail("render.clip", "offset " + number_text(plane.offset) + " puts a plane beyond " +
                                number_text(kMaxWorldCoordinate) + " world units from the origin");
  }

  const Scene& scene_;
  const DeclaredVolume& volume_;
  const SettingNames& names_;
};

}  // namespace

SettingNames::SettingNames(std::string scene_file) : scene_file_(std::move(scene_file)) {}

void SettingNames::set_by_flag(const std::string& key, const std::string& flag) { flags_[key] = flag; }

std::string SettingNames::operator()(const std::string& key) const {
  auto flag = flags_.find(key);
  if (flag != flags_.end()) return flag->second;
  return scene_file_.empty() ? key : scene_file_ + ": " + key;
}

void check_scene_numbers(const Scene& scene, const DeclaredVolume& volume, const SettingNames& names) {
  Checker(scene, volume, names).run();
}

}  // namespace strata
