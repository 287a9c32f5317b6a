#pragma once
// Writing what `strata render` produced: one image, or a stereo pair in the layout the stereo mode
// asks for (separate files, side by side, top and bottom, anaglyph, or one multi-view EXR).
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "output_files.hpp"
#include "sort_last_render.hpp"
#include <strata/core/stereo.hpp>

namespace strata::app {

// check_output_paths for the files the mode writes (separate: x_left and x_right), and for
// multiview: every output must be .exr. Creates nothing.
void check_output_paths(const std::vector<std::string>& outputs, StereoMode mode);

// `separate` turns x.exr into x_left.exr and x_right.exr. Writes into `set`; returns the paths
// written. Throws InputError "<path>: <reason>" for a failed write.
std::vector<std::string> write_views(OutputSet& set, const RenderedViews& views, StereoMode mode,
                                     glm::dvec4 background, const std::vector<std::string>& outputs);

}  // namespace strata::app
