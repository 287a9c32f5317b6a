// Rendering to an error budget (render/tolerance.hpp): on the standard scenes, the settings chosen for
// a tolerance E give a full image within E of the converged reference, and the error the choice
// states is not below the true one by more than 2x.
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <strata/core/errors.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/reference/converged_reference.hpp>
#include <strata/render/renderer.hpp>
#include <strata/render/tolerance.hpp>
#include "test_scenes.hpp"
#include "vulkan_test_support.hpp"

namespace strata {
namespace {

struct ToleranceCase {
  std::string scene;  // in scenes/
  int size;           // the image's width and height
  double tolerance;
};

void PrintTo(const ToleranceCase& c, std::ostream* os) { *os << c.scene << " " << c.size << "^2 E " << c.tolerance; }

std::string case_name(const ::testing::TestParamInfo<ToleranceCase>& info) {
  std::string name = info.param.scene + "_" + std::to_string(info.param.size) + "_" +
                     (info.param.tolerance < 5e-3 ? "1em3" : "1em2");
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

class Tolerance : public testing::VulkanTest, public ::testing::WithParamInterface<ToleranceCase> {};

Scene standard_scene(const ToleranceCase& c) {
  Scene scene = load_scene_file(std::filesystem::path(STRATA_SOURCE_DIR) / "scenes" / (c.scene + ".json"));
  scene.width = scene.height = c.size;
  return scene;
}

TEST_P(Tolerance, FullImageMeetsItAndTheEstimateHoldsWithin2x) {
  const ToleranceCase& c = GetParam();
  Scene scene = standard_scene(c);
  Volume volume = make_volume(scene);
  View view = view_of(scene);
  ToleranceChoice choice =
      choose_for_tolerance(testing::test_instance(), volume, scene.transfer_function, view, c.tolerance);

  view.settings = choice.settings;
  Renderer renderer(testing::test_instance(), volume, scene.transfer_function);
  Frame frame = renderer.render(view);
  ConvergedReference truth = render_converged_reference(volume, scene.transfer_function, eye_views(view).front().rays,
                                                        view.width, view.height, scene.render);
  const double error = image_difference(frame.eyes.front(), truth.image).rmse;
  std::printf("%s E %g: step %g ert %g preintegration %d max_level %d; estimated %.3g, true %.3g (%s reference), %zu pilot "
              "renders\n", c.scene.c_str(), c.tolerance, choice.settings.step, choice.settings.ert_transmittance,
              int(choice.settings.preintegration), choice.settings.max_level, choice.estimated_rmse, error, truth.kind.c_str(),
              choice.tried.size());
  EXPECT_EQ(choice.reference, truth.kind);
  EXPECT_LE(error, c.tolerance);
  EXPECT_LE(error, 2.0 * choice.estimated_rmse);
  EXPECT_LE(choice.estimated_rmse, kPilotMargin * c.tolerance);
}

INSTANTIATE_TEST_SUITE_P(StandardScenes, Tolerance,
                         // Each image larger than the 96-pixel pilot, so the estimate is of other rays.
                         ::testing::Values(ToleranceCase{"ml256", 128, 1e-3}, ToleranceCase{"ml256", 128, 1e-2},
                                           ToleranceCase{"tf-bands", 160, 1e-3}, ToleranceCase{"tf-bands", 160, 1e-2},
                                           ToleranceCase{"sparse", 160, 1e-3}, ToleranceCase{"sphere", 128, 1e-3},
                                           ToleranceCase{"default", 128, 1e-3}),
                         case_name);

using ToleranceLimits = testing::VulkanTest;

// A coarser budget takes fewer samples: the choice follows the tolerance, not the scene's own step.
TEST_F(ToleranceLimits, ALooserToleranceCostsLess) {
  Scene scene = testing::marschner_lobb_scene(48, 64);
  Volume volume = make_volume(scene);
  auto chosen = [&](double tolerance) {
    return choose_for_tolerance(testing::test_instance(), volume, scene.transfer_function, view_of(scene), tolerance);
  };
  ToleranceChoice loose = chosen(1e-2), tight = chosen(1e-3);
  EXPECT_GT(loose.settings.step, tight.settings.step);
  EXPECT_GT(loose.estimated_rmse, tight.estimated_rmse);
}

// What no setting can reach is refused with the best that was, not rendered as if it were met.
TEST_F(ToleranceLimits, AnUnreachableToleranceIsAnInputError) {
  Scene scene = testing::marschner_lobb_scene(32, 32);
  Volume volume = make_volume(scene);
  try {
    choose_for_tolerance(testing::test_instance(), volume, scene.transfer_function, view_of(scene), 1e-9);
    FAIL() << "a tolerance of 1e-9 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not reached on this view"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("estimated at RMSE"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace strata
