#pragma once
// Scenes from JSON (docs/scene.md) and the volumes they name: every key is checked, every field has
// the default listed there, and every error is an InputError naming the file and key.
#include <filesystem>

#include <nlohmann/json_fwd.hpp>

#include "strata/core/scene.hpp"
#include "strata/core/volume.hpp"

namespace strata {

// Throws InputError naming `origin` (a file path, or "<built-in>") and the key path, e.g.
// "scene.json: render.step: must be > 0, got -1".
Scene parse_scene(const nlohmann::json& json, const std::filesystem::path& origin);
Scene load_scene_file(const std::filesystem::path& path);
// The built-in default scene of `strata render` without --scene.
Scene default_scene();

// The file of step `step` (counted from 0) of a "files" pattern.
std::filesystem::path step_file(const VolumeSource& source, int step);
// The source that reads step source.time_step of a "files" pattern as one file (its only step);
// any other source unchanged. What make_volume reads.
VolumeSource single_file_source(const VolumeSource& source);

// Generates or reads the scene's volume (of a time-varying volume, source.time_step). A file's header gives its spacing unless the scene gives one
// (then Volume::warnings says so). Throws InputError for a missing, short or corrupt file, NaN or Inf
// voxels in float data that are not the declared fill value, or an absurd size.
Volume make_volume(const Scene& scene);

}  // namespace strata
