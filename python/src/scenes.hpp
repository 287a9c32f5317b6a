#pragma once
// What every call of the module shares: the process's Vulkan instance, and a scene prepared from the
// Python side's JSON text, array and keyword overrides by the engine's own rules (io/scene_file.hpp,
// io/scene_overrides.hpp), so that a scene renders here as `strata render` renders it.
#include <optional>
#include <string>

#include <nanobind/nanobind.h>

#include <strata/strata.hpp>

#include "arrays.hpp"

namespace strata::python {

// Created at the first call that needs a device, with the validation layer when STRATA_VALIDATION=1.
// Never destroyed: a Renderer that Python collects after the module's teardown still needs it, and
// the process's exit releases it. Thread-safe.
vk::Instance& shared_instance();

struct SceneRequest {
  std::string json;                 // the scene, in the scene file's schema
  std::string origin;               // the scene file, or "scene" for a dict: messages and relative paths
  std::optional<AnyArray> volume;   // the voxels, when the scene names none
  SceneOverrides overrides;
  std::optional<std::string> stereo;  // a stereo mode's name (core/stereo.hpp)
};

// Throws InputError naming the key or keyword at fault.
Scene prepared_scene(const SceneRequest& request);
SettingNames setting_names(const SceneRequest& request);

// "stereo" below the other stats: the frame's, and the renderer's counts so far.
nb::dict frame_stats(const FrameStats& stats, const MultiDeviceRenderer& devices);
nb::list eye_arrays(std::vector<Image>& eyes);
nb::tuple background_of(const Scene& scene);
nb::dict tolerance_stats(const ToleranceChoice& choice);
nb::dict settings_dict(const RenderSettings& settings);

}  // namespace strata::python
