#pragma once
// An RGBA image in linear float, premultiplied alpha, row 0 at the top.
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace strata {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> pixels;  // width * height, row-major

  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), glm::vec4(0.0f)) {}
  glm::vec4& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  const glm::vec4& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

}  // namespace strata
