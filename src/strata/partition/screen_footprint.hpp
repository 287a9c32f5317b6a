#pragma once
// The rectangle of pixels whose rays can meet a world-space box: a brick's screen-space footprint,
// so a brick's dispatch, read-back and compositing touch only the pixels it can cover.
#include <glm/glm.hpp>

#include "strata/core/camera.hpp"
#include "strata/core/partial_image.hpp"

namespace strata {

// Conservative (one pixel of margin around the projected corners). The whole image when the box
// reaches behind a perspective eye (the projection of such a box is unbounded), and an empty
// rectangle when the box projects entirely outside the image.
Rect screen_footprint(const CameraRays& rays, int width, int height, glm::dvec3 lo, glm::dvec3 hi);

}  // namespace strata
