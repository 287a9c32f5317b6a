#pragma once
// The hand example that pins down what IceT's blend mode computes, so that comparing it with
// Strata's "over" means something: two ranks, one colour each, and the three answers IceT could give.
#include <glm/glm.hpp>

#include "icet_compositor.hpp"

namespace strata::icet {

struct BlendConvention {
  glm::vec4 icet{0.0f};                // what IceT composited (rank 0 only)
  glm::vec4 premultiplied_over{0.0f};  // front + (1 - front.a) * back: Strata's over
  glm::vec4 straight_over{0.0f};       // colours taken as not premultiplied
  glm::vec4 reversed{0.0f};            // the composite order read back to front
  bool premultiplied(float tolerance) const;
};

// Every rank calls it (ranks >= 2). The order is {1, 0, 2, ...}: rank 1 in front, so a library that
// ignored the order and blended by rank would give `reversed`. Leaves `icet` configured for 4x4.
BlendConvention check_blend_convention(Compositor& icet, int rank, int ranks);

}  // namespace strata::icet
