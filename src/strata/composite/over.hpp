#pragma once
// The premultiplied "over" operator, for compositing partial images front to back (sort-last).
#include <glm/glm.hpp>

#include "strata/shaders/compositing.h"
#include "strata/core/image.hpp"

namespace strata {

// `front` over `back`, both premultiplied (shaders/compositing.h: the formula the GPU compositor runs).
inline glm::vec4 over(glm::vec4 front, glm::vec4 back) { return shared::over(front, back); }

// accumulated = accumulated over behind, per pixel: adds the next image in front-to-back order.
// Throws std::invalid_argument if the sizes differ. Large images are blended on several threads.
void blend_behind(Image& accumulated, const Image& behind);

}  // namespace strata
