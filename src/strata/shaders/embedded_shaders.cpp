#include "strata/shaders/embedded_shaders.hpp"

#include <cstdint>

#include "ray_cast.spv.h"
#include "sampling_loop.spv.h"
#include "composite.spv.h"

namespace strata::shaders {

std::span<const std::uint32_t> ray_cast() { return ray_cast_spv; }
std::span<const std::uint32_t> sampling_loop() { return sampling_loop_spv; }
std::span<const std::uint32_t> composite() { return composite_spv; }

}  // namespace strata::shaders
