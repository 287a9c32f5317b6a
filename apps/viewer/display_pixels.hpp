#pragma once
// The host side of presenting: a rendered image (linear, premultiplied float) becomes the 8-bit sRGB
// bytes a swapchain image holds, and a read-back swapchain image becomes an image again for PNG files.
#include <array>
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include <strata/core/image.hpp>
#include <strata/vk/swapchain.hpp>

namespace strata::viewer {

// Linear [0, 1] to the nearest 8-bit sRGB code, exactly as write_png rounds (the IEC 61966-2-1 curve,
// not a gamma approximation), by binary search over the 255 code boundaries instead of a pow per
// channel: a 512 x 512 frame converts in about a millisecond.
class SrgbEncoder {
 public:
  SrgbEncoder();
  std::uint8_t encode(double linear) const;

 private:
  std::array<double, 255> boundaries_;  // boundaries_[k]: the linear value encoding to k + 0.5
};

// Fills `out` (width * height * 4 bytes, row 0 at the top) with `image` scaled to width x height by
// nearest neighbour (the half-resolution frames shown while moving), composited over the straight
// `background` as write_png does, in the swapchain's byte order.
void encode_for_display(const Image& image, glm::dvec4 background, vk::PixelOrder order, int width, int height,
                        std::byte* out);

// The inverse for screenshots: bytes in `order` back to linear premultiplied RGBA, so that write_png
// reproduces the same bytes.
Image decode_display_pixels(const std::byte* pixels, vk::PixelOrder order, int width, int height);

}  // namespace strata::viewer
