// Clipping on the CPU: the shared rule of shaders/rays.h, the brick test, the scene keys, and both
// references on a homogeneous box cut by planes and a crop box against the closed form
// c (1 - exp(-sigma L)), L the clipped chord, at any step (docs/optics.md, "Clipping").
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <strata/core/clipping.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/reference/exact_reference.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/shaders/rays.h>

#include "clipped_chord.hpp"
#include "test_scenes.hpp"

namespace strata {
namespace {

using testing::clipped_chord;

// Max abs error over every pixel and channel against the closed form; `covered` counts the pixels
// whose clipped chord is not 0, `cut` those whose chord the clipping shortened.
template <class Render>
double worst_error(const Scene& scene, const Volume& volume, Render render, int* covered = nullptr,
                   int* cut = nullptr) {
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  Image image = render(rays);
  glm::dvec4 tf = scene.transfer_function.evaluate(0.5);
  int seen = 0, shortened = 0;
  double worst = testing::max_abs_error(image, [&](int x, int y) {
    Ray ray = pixel_ray(rays, x, y, scene.width, scene.height);
    double length = clipped_chord(ray.origin, ray.direction, volume.box_lo(), volume.box_hi(), scene.render.clip);
    double whole = testing::chord_length(ray.origin, ray.direction, volume.box_lo(), volume.box_hi());
    seen += length > 0.0;
    shortened += length < whole - 1e-9;
    double alpha = -std::expm1(-tf.w * length);
    return glm::dvec4(glm::dvec3(tf) * alpha, alpha);
  });
  if (covered != nullptr) *covered = seen;
  if (cut != nullptr) *cut = shortened;
  return worst;
}

Scene cut_box_scene() {
  Scene scene = testing::constant_box_scene({0.9, 0.6, 0.3}, 1.3);
  scene.camera.eye = {2.7, -3.1, 1.9};
  scene.width = scene.height = 40;
  scene.render.clip = testing::oblique_cut();
  return scene;
}

TEST(ClipRule, AHalfSpaceNarrowsTheIntervalFromTheSideItsNormalPointsTo) {
  double enter = 0.0, exit = 10.0;
  // x >= 2 along +x from the origin: the interval starts at 2.
  EXPECT_TRUE(shared::clip_to_half_space(glm::dvec3(0.0), glm::dvec3(1, 0, 0), glm::dvec3(1, 0, 0), 2.0, enter, exit));
  EXPECT_EQ(enter, 2.0);
  EXPECT_EQ(exit, 10.0);
  // -x >= -3 (x <= 3): it ends at 3.
  EXPECT_TRUE(shared::clip_to_half_space(glm::dvec3(0.0), glm::dvec3(1, 0, 0), glm::dvec3(-1, 0, 0), -3.0, enter, exit));
  EXPECT_EQ(enter, 2.0);
  EXPECT_EQ(exit, 3.0);
}

TEST(ClipRule, ARayParallelToThePlaneIsKeptOrCutByItsOrigin) {
  double enter = 0.0, exit = 10.0;
  EXPECT_TRUE(shared::clip_to_half_space(glm::dvec3(0.5, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0), 0.5, enter, exit));
  EXPECT_EQ(enter, 0.0);
  EXPECT_EQ(exit, 10.0);
  EXPECT_FALSE(shared::clip_to_half_space(glm::dvec3(0.4, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0), 0.5, enter, exit));
}

TEST(ClipRule, ACropEqualToTheBoxLeavesTheIntervalBitForBit) {
  glm::dvec3 o(2.7, -3.1, 1.9), d = glm::normalize(glm::dvec3(-0.61, 0.77, -0.43));
  glm::dvec3 lo(-1.0, -0.75, -0.5), hi(1.0, 0.75, 0.5);
  double enter, exit;
  ASSERT_TRUE(shared::intersect_box(o, d, lo, hi, enter, exit));
  double e2 = enter, x2 = exit;
  EXPECT_TRUE(shared::clip_to_crop(o, d, lo, hi, e2, x2));
  EXPECT_EQ(e2, enter);
  EXPECT_EQ(x2, exit);
}

TEST(ClipRule, BricksOutsideTheCropOrBehindAPlaneAreClippedAway) {
  Clipping clip;
  clip.crop = CropBox{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};
  EXPECT_TRUE(box_clipped_away(clip, {-2, -2, -2}, {-0.5, 1, 1}, 0.1));
  EXPECT_FALSE(box_clipped_away(clip, {-2, -2, -2}, {-0.05, 1, 1}, 0.1));  // within the margin: kept
  EXPECT_FALSE(box_clipped_away(clip, {0.5, 0.5, 0.5}, {2, 2, 2}, 0.0));
  Clipping plane;
  plane.planes.push_back({{2.0, 2.0, 0.0}, 2.0});  // x + y >= 1, given with a normal of length 2.8
  EXPECT_TRUE(box_clipped_away(plane, {-1, -1, -1}, {0.4, 0.4, 1}, 0.0));
  EXPECT_FALSE(box_clipped_away(plane, {-1, -1, -1}, {0.6, 0.6, 1}, 0.0));
  EXPECT_FALSE(box_clipped_away(Clipping{}, {-1, -1, -1}, {1, 1, 1}, 0.0));
}

TEST(ClipRule, ProblemsNameTheKey) {
  Clipping clip;
  clip.crop = CropBox{{0, 0, 0}, {1, 0, 1}};
  EXPECT_EQ(clipping_problem(clip), "render.crop: min [0, 0, 0] is not below max [1, 0, 1] in y");
  clip.crop.reset();
  clip.planes.push_back({{0, 0, 0}, 1.0});
  EXPECT_EQ(clipping_problem(clip), "render.clip: plane 0's normal [0, 0, 0] is not a finite, non-zero vector");
  clip.planes.assign(7, ClipPlane{});
  EXPECT_EQ(clipping_problem(clip), "render.clip: 7 planes, at most 6");
}

TEST(ClipScene, CropAndPlanesParse) {
  nlohmann::json j = nlohmann::json::parse(R"({"volume": {"generator": "constant", "dims": [2, 2, 2]},
    "render": {"crop": {"min": [-1, -2, -3], "max": [1, 2, 3]},
               "clip": [{"normal": [0, 0, 2], "offset": 0.5}, {"normal": [1, 0, 0], "offset": -1}]}})");
  Scene scene = parse_scene(j, "scene.json");
  ASSERT_TRUE(scene.render.clip.crop.has_value());
  EXPECT_EQ(scene.render.clip.crop->lo, glm::dvec3(-1, -2, -3));
  EXPECT_EQ(scene.render.clip.crop->hi, glm::dvec3(1, 2, 3));
  ASSERT_EQ(scene.render.clip.planes.size(), 2u);
  EXPECT_EQ(scene.render.clip.planes[0], (ClipPlane{{0, 0, 2}, 0.5}));
  EXPECT_EQ(unit_plane(scene.render.clip.planes[0]), (ClipPlane{{0, 0, 1}, 0.25}));
  EXPECT_FALSE(parse_scene(nlohmann::json::parse(R"({"volume": {"generator": "constant", "dims": [2, 2, 2]}})"),
                           "scene.json").render.clip.active());
}

TEST(ClipScene, BadKeysAreOneLineErrorsNamingTheKey) {
  auto error_of = [](const std::string& render) {
    try {
      parse_scene(nlohmann::json::parse(R"({"volume": {"generator": "constant", "dims": [2, 2, 2]}, "render": )" +
                                        render + "}"),
                  "scene.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(parsed without error)");
  };
  EXPECT_EQ(error_of(R"({"crop": {"min": [0, 0, 0], "max": [1, 1]}})"),
            "scene.json: render.crop.max: expected [x, y, z], three numbers");
  EXPECT_EQ(error_of(R"({"crop": {"max": [1, 1, 1]}})"), "scene.json: render.crop: needs both \"min\" and \"max\"");
  EXPECT_EQ(error_of(R"({"clip": [{"normal": [1, 0, 0]}]})"),
            "scene.json: render.clip[0]: needs both \"normal\" and \"offset\"");
  EXPECT_EQ(error_of(R"({"clip": [{"normal": [1, 0, 0], "offset": 0, "side": 1}]})"),
            "scene.json: render.clip[0].side: unknown key");
  EXPECT_EQ(error_of(R"({"clip": 3})"), "scene.json: render.clip: expected an array of planes, got number");
}

TEST(ClipReference, ObliquePlaneAndCropMatchTheClosedFormAtEveryStep) {
  Scene scene = cut_box_scene();
  Volume volume = make_volume(scene);
  for (double step : {0.01, 0.03, 0.1, 0.37, 1.0, 2.5, 5.0}) {
    scene.render.step = step;
    int covered = 0, cut = 0;
    double error = worst_error(scene, volume, [&](const CameraRays& rays) {
      return render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
    }, &covered, &cut);
    EXPECT_LE(error, 1e-6) << "step " << step;
    EXPECT_GT(covered, 200);
    EXPECT_GT(cut, 200) << "the clipping should shorten many chords";
  }
}

TEST(ClipReference, TheExactReferenceMatchesTheClosedForm) {
  Scene scene = cut_box_scene();
  Volume volume = make_volume(scene);
  double error = worst_error(scene, volume, [&](const CameraRays& rays) {
    return render_exact_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render).image;
  });
  EXPECT_LE(error, 1e-6);
}

TEST(ClipReference, APlaneThroughTheEyeAndAPlaneAlongTheRays) {
  Scene scene = testing::constant_box_scene({0.2, 0.8, 0.5}, 2.0);
  scene.camera.eye = {2.7, -3.1, 1.9};
  scene.width = scene.height = 40;
  glm::dvec3 normal = glm::normalize(glm::cross(scene.camera.target - scene.camera.eye, glm::dvec3(0.2, 0.3, 1.0)));
  scene.render.clip.planes = {{normal, glm::dot(normal, scene.camera.eye)}};
  Volume volume = make_volume(scene);
  int covered = 0;
  for (double step : {0.05, 0.7}) {
    scene.render.step = step;
    EXPECT_LE(worst_error(scene, volume, [&](const CameraRays& rays) {
      return render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
    }, &covered), 1e-6) << "through the eye, step " << step;
    EXPECT_GT(covered, 100);
    EXPECT_LT(covered, 40 * 40 / 2 + 200) << "about half the view is cut";
  }
  // Orthographic along y: every ray runs parallel to the plane x >= 0.3, which keeps or cuts it whole.
  scene.camera.projection = Projection::orthographic;
  scene.camera.eye = {0.0, -4.0, 0.0};
  scene.camera.target = {0.0, 0.0, 0.0};
  scene.camera.up = {0, 0, 1};
  scene.camera.ortho_height = 2.6;
  scene.render.clip.planes = {{{1.0, 0.0, 0.0}, 0.3}};
  EXPECT_LE(worst_error(scene, volume, [&](const CameraRays& rays) {
    return render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
  }, &covered), 1e-6);
  EXPECT_GT(covered, 100);
}

TEST(ClipReference, ACropOfTheWholeVolumeEqualsNoCropAndOneOutsideIsTransparent) {
  Scene scene = testing::marschner_lobb_scene(24, 32);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  Image plain = render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, scene.render);
  RenderSettings whole = scene.render;
  whole.clip.crop = CropBox{volume.box_lo(), volume.box_hi()};
  EXPECT_EQ(render_reference(volume, scene.transfer_function, rays, scene.width, scene.height, whole).pixels,
            plain.pixels);
  RenderSettings outside = scene.render;
  outside.clip.crop = CropBox{glm::dvec3(5.0), glm::dvec3(6.0)};
  for (const glm::vec4& p : render_reference(volume, scene.transfer_function, rays, scene.width, scene.height,
                                             outside).pixels)
    EXPECT_EQ(p, glm::vec4(0.0f));
}

}  // namespace
}  // namespace strata
