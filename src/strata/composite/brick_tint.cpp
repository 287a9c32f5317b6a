#include "strata/composite/brick_tint.hpp"

#include <array>
#include <cstddef>

namespace strata {
namespace {

// Tableau 10 (sRGB 4E79A7 F28E2B E15759 76B7B2 59A14F EDC948 B07AA1 FF9DA7 9C755F BAB0AC), decoded to
// linear with the exact sRGB curve, since the tint is applied to linear colours and the PNG writer
// encodes them again: a white pixel comes out as the palette's own colour. The first eight are
// saturated and far apart, so the bricks of 8 devices are told apart by hue.
constexpr std::array<glm::vec3, 10> kPalette{{
    {0.0762f, 0.1912f, 0.3864f},
    {0.8879f, 0.2705f, 0.0242f},
    {0.7529f, 0.0953f, 0.0999f},
    {0.1812f, 0.4735f, 0.4452f},
    {0.0999f, 0.3564f, 0.0782f},
    {0.8469f, 0.5841f, 0.0648f},
    {0.4342f, 0.1946f, 0.3564f},
    {1.0000f, 0.3372f, 0.3864f},
    {0.3325f, 0.1779f, 0.1144f},
    {0.4910f, 0.4342f, 0.4125f},
}};

// Rec. 709 luminance weights, for linear RGB.
constexpr glm::vec3 kLuminance{0.2126f, 0.7152f, 0.0722f};

}  // namespace

glm::vec3 brick_colour(int brick) { return kPalette[std::size_t(brick) % kPalette.size()]; }

// Luminance times the colour rather than the colour times the colour: a plain product would turn a
// blue transfer function under an orange brick nearly black, hiding the brick; the luminance keeps the
// shape and shading of every brick whatever the transfer function's hue. The weights sum to 1, so the
// luminance is at most the largest channel and the result stays <= alpha.
void tint_partial(PartialImage& partial, glm::vec3 colour) {
  for (glm::vec4& pixel : partial.pixels) {
    const float luminance = glm::dot(glm::vec3(pixel), kLuminance);
    pixel = glm::vec4(luminance * colour, pixel.a);
  }
}

}  // namespace strata
