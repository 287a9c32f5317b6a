#pragma once
// --crop and --clip, the same on `strata render` and `strata view`: a crop box x0,y0,z0,x1,y1,z1 and
// repeatable planes nx,ny,nz,d (render.crop, render.clip; docs/scene.md). The values are checked with
// the scene's keys (core/clipping.hpp, clipping_problem) once the scene is prepared.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <strata/core/clipping.hpp>
#include <strata/io/scene_checks.hpp>

namespace strata::app {

struct ClippingFlags {
  std::string crop;               // x0,y0,z0,x1,y1,z1: replaces render.crop
  std::vector<std::string> clip;  // nx,ny,nz,d each (repeatable): replaces render.clip
};

void add_clipping_flags(CLI::App* command, ClippingFlags& flags);
// Throws InputError "--crop: expected x0,y0,z0,x1,y1,z1, 6 finite numbers, got ..." (or --clip's).
void apply_clipping_flags(const ClippingFlags& flags, Clipping& clip);
// Messages about the prepared scene's clipping name the flag that set it.
void name_clipping_flags(const ClippingFlags& flags, SettingNames& names);

}  // namespace strata::app
