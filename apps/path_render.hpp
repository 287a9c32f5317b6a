#pragma once
// `strata render --path path.json --frames N --out movie/%04d.png`: a movie along a camera path
// (docs/scene.md#camera-paths). The scene gives the volume, transfer function, image size and render
// settings; the path's keyframes give the camera and stereo settings (--stereo, --eye-separation and
// --convergence override the path's). One Renderer renders every frame, so the volume is uploaded
// once; frame i shows time step i mod T of a time-varying volume.
//
// Every frame is checked before the first renders (its camera against the ray caster's limits,
// preflight's rules), and the movie is one OutputSet: its frames are renamed into place only when
// all are written, so a failed run leaves no frame and no folder it made.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <strata/core/scene.hpp>
#include <strata/io/scene_checks.hpp>
#include "sort_last_render.hpp"

namespace strata::app {

struct PathRenderRequest {
  std::string path_file;
  std::string frames;  // --frames as given; required with --path
  bool frames_given = false;
  std::vector<std::string> outputs;
  std::string stats;  // --stats: the report `strata render` writes, over the movie's frames
  bool quiet = false;
  std::optional<StereoMode> stereo;  // the flags, over the path's
  std::optional<double> eye_separation, convergence;
  SortLastOptions sort_last;           // devices, bricks, blend, residency
  std::function<Scene()> prepare_scene;  // the scene with the command's other flags applied
  SettingNames names;                    // how messages name the scene's settings
};

// Returns the exit code (0, or 3 for validation messages). Throws InputError for bad input, before
// anything is written.
int run_path_render(const PathRenderRequest& request);

}  // namespace strata::app
