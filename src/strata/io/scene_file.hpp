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

// The application's voxels, for a scene that names no volume of its own: dims.x * dims.y * dims.z
// voxels of `type`, x fastest, as Volume::data holds them. Borrowed, not copied: the memory must
// outlive every scene, volume and renderer made from it, and stay unchanged while they exist.
struct VoxelArray {
  const void* voxels = nullptr;
  glm::ivec3 dims{0};
  VoxelType type = VoxelType::uint8;
};
// A scene whose volume is `array` (VolumeSource::given), as a raw file of the same voxels would be:
// the scene's spacing, float32 data mapping the scene's volume.range (default [0, 1]) to [0, 1].
// "volume" may be absent or hold "range" alone. Throws InputError naming `origin` and the key as
// parse_scene does; for the array, "volume: " and what is wrong (dims out of range, a misaligned
// pointer, a range for integer voxels, the first NaN or Inf voxel and its position).
Scene parse_scene(const nlohmann::json& json, const std::filesystem::path& origin, const VoxelArray& array);
Scene load_scene_file(const std::filesystem::path& path);
// A scene's "camera" and "stereo" objects alone, checked as parse_scene checks them (a camera path's
// keyframes hold them). Errors name `origin` and the key under `prefix`:
// "path.json: keyframes[2].camera.eye: expected [x, y, z], three numbers".
Camera parse_scene_camera(const nlohmann::json& json, const std::string& origin, const std::string& prefix);
StereoSettings parse_scene_stereo(const nlohmann::json& json, const std::string& origin, const std::string& prefix);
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
