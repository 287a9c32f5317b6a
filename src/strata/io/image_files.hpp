#pragma once
// Image files: OpenEXR (32-bit float, premultiplied, lossless: the renderer's real output and the
// compositor's partial images) and PNG (8-bit sRGB, straight alpha: for people and screenshot tests).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "strata/core/image.hpp"

namespace strata {

// The exact sRGB transfer curve (IEC 61966-2-1), not the 2.2 gamma approximation.
double srgb_encode(double linear);
double srgb_decode(double encoded);

// No image holding a NaN or Inf is ever written: every writer calls this first. Throws
// std::runtime_error "<path>: refusing to write an image with <n> NaN or Inf pixels (first at x, y)",
// since such pixels are a renderer bug rather than bad input.
void check_finite(const Image& image, const std::filesystem::path& path);

// Writes a scanline EXR with FLOAT channels R, G, B, A (premultiplied, as EXR defines it) and ZIP
// compression. `attributes` become string attributes of the header (e.g. a partial image's brick
// bounds). Throws std::invalid_argument for an empty or inconsistent image or an attribute name that
// is empty or clashes with a standard one, std::runtime_error naming the path if the image holds a NaN
// or Inf (check_finite), std::system_error "<path>: <reason>" when the file cannot be opened or a write
// or the close fails (a full disk: "No space left on device"), and std::runtime_error naming the path
// for another OpenEXR failure. A failed write leaves what it wrote (OutputSet, in apps/, writes to a
// temporary file and removes it).
void write_exr(const Image& image, const std::filesystem::path& path,
               const std::map<std::string, std::string>& attributes = {});

struct ExrImage {
  Image image;
  std::map<std::string, std::string> attributes;  // the header's string attributes, others skipped
};

// Reads any flat EXR (scanline or tiled, part 0) into an image the size of its display window: data
// window pixels land at their place in it, pixels outside the data window are transparent (0) and
// data outside the display window is dropped. Channels R, G, B, A in any pixel type; a missing A
// reads as 1 (opaque), a missing colour channel as 0. Throws InputError "<path>: <what>" (one line)
// for a missing, unreadable or corrupt file.
ExrImage read_exr(const std::filesystem::path& path);

// Writes an 8-bit sRGB RGBA PNG: the premultiplied image composited over `background` (straight RGBA
// in [0, 1]), un-premultiplied, clamped, sRGB encoded, rounded to nearest; alpha stays linear.
// Throws std::runtime_error naming the path if the image holds a NaN or Inf, and std::system_error
// "<path>: <reason>" when the file cannot be opened or a write or the close fails, as write_exr.
void write_png(const Image& image, glm::dvec4 background, const std::filesystem::path& path);

// The PNG file write_png writes, in memory (an inline image in a notebook). Throws as write_png does,
// with no path to name.
std::vector<std::uint8_t> png_file_bytes(const Image& image, glm::dvec4 background);

// The bytes write_png stores, without the file: straight 8-bit sRGB RGBA over `background`, 4 per
// pixel, row-major. For measuring errors on what people see (strata bench sweep).
std::vector<std::uint8_t> srgb8_pixels(const Image& image, glm::dvec4 background);

// Reads a PNG (8-bit RGB/RGBA sRGB; other PNG formats are converted by libpng) into linear
// premultiplied float, the inverse of write_png up to quantization (the background is not
// recoverable). Throws InputError "<path>: <what>" for a missing or corrupt file.
Image read_png(const std::filesystem::path& path);

}  // namespace strata
