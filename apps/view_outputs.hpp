#pragma once
// Writing what `strata render` produced: one image, or a stereo pair in the layout the stereo mode
// asks for (separate files, side by side, top and bottom, anaglyph, or one multi-view EXR).
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "sort_last_render.hpp"
#include "stereo.hpp"

namespace strata::app {

// check_output_paths, and for multiview: every output must be .exr.
void check_output_paths(const std::vector<std::string>& outputs, StereoMode mode);

// `separate` turns x.exr into x_left.exr and x_right.exr. Returns the paths written.
std::vector<std::string> write_views(const RenderedViews& views, StereoMode mode, glm::dvec4 background,
                                     const std::vector<std::string>& outputs);

}  // namespace strata::app
