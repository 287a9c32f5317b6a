#pragma once
// Camera path files (docs/scene.md#camera-paths): what `strata view --record` writes and `strata render
// --path` reads. One JSON object, parsed as strictly as a scene (io/strict_json.hpp):
//
//   {"keyframes": [{"camera": {...}, "stereo": {...}}, ...]}
//
// each "camera" and "stereo" exactly a scene's (the same keys, defaults and checks), "stereo"
// optional. At least one keyframe (one is a still), at most kMaxKeyframes, all of one projection.
//
// Plain functions: any thread. Errors are InputError, one line naming the file and the key:
// "path.json: keyframes[1].camera.eye: expected [x, y, z], three numbers".
#include <filesystem>
#include <string>

#include "strata/core/camera_path.hpp"

namespace strata {

inline constexpr int kMaxKeyframes = 100000;

CameraPath load_camera_path(const std::filesystem::path& file);
// Parses a path file's text; `name` is how messages name it.
CameraPath parse_camera_path(const std::string& text, const std::string& name);
// The file's text for `path`: every number written to round-trip exactly (a keyframe rendered from the
// file is the camera that was recorded), one keyframe a line. Stereo only where a keyframe has any.
std::string camera_path_text(const CameraPath& path);

}  // namespace strata
