#pragma once
// A partial image: the premultiplied RGBA32F pixels one brick contributes, over the rectangle of the
// full image that the brick can cover (its screen-space footprint).
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace strata {

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;  // [x, x + width) x [y, y + height)
  bool empty() const { return width <= 0 || height <= 0; }
  std::size_t area() const { return empty() ? 0 : std::size_t(width) * std::size_t(height); }
  bool operator==(const Rect&) const = default;
};

struct PartialImage {
  int brick = -1;
  Rect rect;
  std::vector<glm::vec4> pixels;  // rect.width * rect.height, row-major, row 0 at the rect's top
  const glm::vec4& at(int x, int y) const {  // full-image coordinates inside rect
    return pixels[std::size_t(y - rect.y) * std::size_t(rect.width) + std::size_t(x - rect.x)];
  }
};

}  // namespace strata
