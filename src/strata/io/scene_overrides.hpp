#pragma once
// What a program changes in a scene after reading it: the `strata render` flags, the Python module's
// keyword arguments. One rule for both: each override is checked as the scene key it replaces is, an
// override beats the scene, and one that fixes what render.tolerance would choose (the step, the
// termination threshold, pre-integration, adaptive sampling) turns the scene's tolerance off.
//
// Plain values and functions: any thread. Throws InputError (core/errors.hpp).
#include <optional>
#include <string>

#include "strata/core/scene.hpp"
#include "strata/io/scene_checks.hpp"

namespace strata {

struct SceneOverrides {
  std::optional<int> width, height;
  std::optional<double> step, ert_transmittance, tolerance, level_tolerance;
  std::optional<int> max_level;
  std::optional<bool> skipping, shading, preintegration;
  std::optional<Filter> filter;
  std::optional<StereoMode> stereo;
  std::optional<double> eye_separation, convergence;
};

// How messages name an override: the command's flag ("--eye-separation") or a keyword argument
// ("eye_separation=").
enum class OverrideStyle { flag, keyword };
std::string override_name(const char* field, OverrideStyle style);

// Checks `overrides` (each as its scene key is checked: "--width: must be in [1, 16384], got 0") and
// applies them to `scene`. Also throws when the result is stereo with a camera that is not perspective.
void apply_overrides(Scene& scene, const SceneOverrides& overrides, OverrideStyle style);

// How messages about the prepared scene name its settings: by the override that set one, else by the
// scene file's key. `scene_file`: empty for the built-in scene.
SettingNames override_setting_names(const std::string& scene_file, const SceneOverrides& overrides,
                                    OverrideStyle style);

}  // namespace strata
