#pragma once
// The premultiplied "over" operator, for compositing partial images front to back (sort-last).
#include <glm/glm.hpp>

#include "image.hpp"

namespace strata {

// `front` over `back`, both premultiplied. Associative, so partial images can be merged in any
// grouping as long as their visibility order is kept; transparent (0) is its identity.
inline glm::vec4 over(glm::vec4 front, glm::vec4 back) { return front + (1.0f - front.a) * back; }

// accumulated = accumulated over behind, per pixel: adds the next image in front-to-back order.
// Throws std::invalid_argument if the sizes differ. Large images are blended on several threads.
void blend_behind(Image& accumulated, const Image& behind);

}  // namespace strata
