#pragma once
// A stereo pair's left and right images laid out for a display or a file.
#include <filesystem>
#include <utility>

#include "strata/core/image.hpp"

namespace strata {

Image side_by_side(const Image& left, const Image& right);  // left eye on the left, 2w x h
Image top_bottom(const Image& left, const Image& right);    // left eye on top, w x 2h

// Red-cyan anaglyph with Dubois' least-squares matrices, which keep colours far better than taking
// the red channel of one eye and green and blue of the other. Applied to the linear premultiplied
// colours; alpha is the larger of the two eyes'. Results are clamped to [0, 1].
Image anaglyph_dubois(const Image& left, const Image& right);

// An OpenEXR multi-view file: the standard multiView attribute lists "left" and "right"; the left
// eye, the default view, has channels R, G, B, A and the right eye right.R, right.G, right.B, right.A,
// so compositing tools open both eyes from one file. 32-bit float, premultiplied. Throws
// std::system_error "<path>: <reason>" when a write or the close fails, as write_exr.
void write_multiview_exr(const Image& left, const Image& right, const std::filesystem::path& path);
// Throws InputError naming the file when it lacks either view.
std::pair<Image, Image> read_multiview_exr(const std::filesystem::path& path);

}  // namespace strata
