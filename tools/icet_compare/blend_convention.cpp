#include "blend_convention.hpp"

#include <cmath>
#include <numeric>
#include <vector>

namespace strata::icet {
namespace {

// Premultiplied colours whose three candidate answers differ in every channel.
constexpr glm::vec4 kFront{0.4f, 0.1f, 0.0f, 0.5f};
constexpr glm::vec4 kBack{0.2f, 0.6f, 0.3f, 0.8f};

float max_abs(glm::vec4 a, glm::vec4 b) {
  const glm::vec4 d = glm::abs(a - b);
  return std::max(std::max(d.x, d.y), std::max(d.z, d.w));
}

}  // namespace

bool BlendConvention::premultiplied(float tolerance) const {
  return max_abs(icet, premultiplied_over) <= tolerance && max_abs(icet, straight_over) > tolerance &&
         max_abs(icet, reversed) > tolerance;
}

BlendConvention check_blend_convention(Compositor& icet, int rank, int ranks) {
  constexpr int kSize = 4;
  std::vector<int> order(static_cast<std::size_t>(ranks));
  std::iota(order.begin(), order.end(), 0);
  std::swap(order[0], order[1]);
  icet.configure(kSize, kSize, order);
  icet.use(methods().front());
  const glm::vec4 mine = rank == 1 ? kFront : rank == 0 ? kBack : glm::vec4(0.0f);
  const std::vector<glm::vec4> buffer(kSize * kSize, mine);
  const float* out = icet.composite(buffer, Rect{0, 0, kSize, kSize});

  BlendConvention c;
  if (out) c.icet = {out[0], out[1], out[2], out[3]};
  c.premultiplied_over = kFront + (1.0f - kFront.a) * kBack;
  const float alpha = kFront.a + (1.0f - kFront.a) * kBack.a;
  c.straight_over = glm::vec4(glm::vec3(kFront) * kFront.a + glm::vec3(kBack) * (1.0f - kFront.a), alpha);
  c.reversed = kBack + (1.0f - kBack.a) * kFront;
  return c;
}

}  // namespace strata::icet
