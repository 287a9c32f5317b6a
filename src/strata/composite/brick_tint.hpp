#pragma once
// `strata render --debug bricks`: each brick's partial image tinted by a colour of its own before it is
// composited, so that the kd partition over the devices shows in the image.
#include <glm/glm.hpp>

#include "strata/core/partial_image.hpp"

namespace strata {

// The linear RGB colour of brick `brick` (>= 0): a fixed palette of ten (Tableau 10), repeating, so
// that a brick's colour is the same in every run, eye and frame.
glm::vec3 brick_colour(int brick);

// Replaces each pixel's premultiplied colour by its luminance times `colour`, alpha unchanged: the
// pixel stays premultiplied (colour <= alpha) and finite when it was, and compositing is untouched.
void tint_partial(PartialImage& partial, glm::vec3 colour);

}  // namespace strata
