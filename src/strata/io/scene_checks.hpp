#pragma once
// The checks of a prepared scene (its file read, the command's flags applied) that need all of it at
// once: coordinates beyond what the ray caster's float arithmetic holds, pixels finer than float
// resolution (a blank or uniform image), a step too small for the view. Made once, before any voxel is
// read, against the volume as its header declares it; each message names the setting at fault as the
// user wrote it: the flag ("--step: ..."), or the scene file and key ("scene.json: render.step: ...").
//
// Thread-safe. Errors are InputError (scene.hpp).
#include <map>
#include <string>

#include "strata/io/declared_volume.hpp"
#include "strata/core/scene.hpp"

namespace strata {

// World coordinates and lengths the ray caster handles: float arithmetic squares coordinates (1e19
// squared is beyond float's 3.4e38) and divides by lengths (the shading threshold of a spacing below
// about 1e-22 overflows float).
inline constexpr double kMaxWorldCoordinate = 1e18;
inline constexpr double kMinWorldLength = 1e-18;

// How messages name a setting of a prepared scene.
class SettingNames {
 public:
  // `scene_file`: the file the scene was read from; empty for the built-in scene.
  explicit SettingNames(std::string scene_file = {});
  // `flag` (e.g. "--step") set scene key `key` (e.g. "render.step") after the file was read.
  void set_by_flag(const std::string& key, const std::string& flag);
  // "--step", or "scene.json: render.step", or "render.step" for the built-in scene.
  std::string operator()(const std::string& key) const;

 private:
  std::string scene_file_;
  std::map<std::string, std::string> flags_;
};

// Throws InputError "<setting>: <problem>" for the first problem found: camera vectors, the
// orthographic height, spacing, the volume's extent, stereo separation and convergence beyond
// [kMinWorldLength, kMaxWorldCoordinate]; pixels that float coordinates or directions cannot tell
// apart; a step that is not finite and > 0 or too small for the view (lattice_range_problem); an
// early-termination threshold outside [0, 1).
void check_scene_numbers(const Scene& scene, const DeclaredVolume& volume, const SettingNames& names);

}  // namespace strata
