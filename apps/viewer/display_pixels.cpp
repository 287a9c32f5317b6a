#include "viewer/display_pixels.hpp"

#include <algorithm>
#include <cmath>

#include <strata/io/image_files.hpp>

namespace strata::viewer {
namespace {

double clamp01(double v) { return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; }  // NaN goes to 0

std::uint8_t to_byte(double unit) { return std::uint8_t(std::lround(clamp01(unit) * 255.0)); }

// Which byte of a pixel holds red, green, blue, alpha.
std::array<int, 4> channel_offsets(vk::PixelOrder order) {
  return order == vk::PixelOrder::bgra ? std::array<int, 4>{2, 1, 0, 3} : std::array<int, 4>{0, 1, 2, 3};
}

}  // namespace

SrgbEncoder::SrgbEncoder() {
  for (std::size_t k = 0; k < boundaries_.size(); ++k) boundaries_[k] = srgb_decode((double(k) + 0.5) / 255.0);
}

std::uint8_t SrgbEncoder::encode(double linear) const {
  if (!(linear > 0.0)) return 0;  // NaN too, as write_png
  // Codes whose upper boundary is at or below the value: lround's halves go up, as here.
  return std::uint8_t(std::upper_bound(boundaries_.begin(), boundaries_.end(), linear) - boundaries_.begin());
}

void encode_for_display(const Image& image, glm::dvec4 background, vk::PixelOrder order, int width, int height,
                        std::byte* out) {
  static const SrgbEncoder encoder;
  const std::array<int, 4> at = channel_offsets(order);
  const glm::dvec3 under = glm::dvec3(background) * background.a;
  for (int y = 0; y < height; ++y) {
    const int sy = int(std::int64_t(y) * image.height / height);
    for (int x = 0; x < width; ++x) {
      const glm::dvec4 c(image.at(int(std::int64_t(x) * image.width / width), sy));
      const glm::dvec3 rgb = glm::dvec3(c) + (1.0 - c.a) * under;
      const double alpha = c.a + (1.0 - c.a) * background.a;
      const glm::dvec3 straight = alpha > 0.0 ? rgb / alpha : glm::dvec3(0.0);
      auto* p = reinterpret_cast<std::uint8_t*>(out) + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4;
      for (int i = 0; i < 3; ++i) p[at[std::size_t(i)]] = encoder.encode(straight[i]);
      p[at[3]] = to_byte(alpha);
    }
  }
}

Image decode_display_pixels(const std::byte* pixels, vk::PixelOrder order, int width, int height) {
  std::array<double, 256> linear{};
  for (int i = 0; i < 256; ++i) linear[std::size_t(i)] = srgb_decode(i / 255.0);
  const std::array<int, 4> at = channel_offsets(order);
  Image image(width, height);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(pixels) + i * 4;
    const double alpha = p[at[3]] / 255.0;
    image.pixels[i] = glm::vec4(glm::dvec4(linear[p[at[0]]] * alpha, linear[p[at[1]]] * alpha,
                                           linear[p[at[2]]] * alpha, alpha));
  }
  return image;
}

}  // namespace strata::viewer
