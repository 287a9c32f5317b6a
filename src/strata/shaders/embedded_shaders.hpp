#pragma once
// SPIR-V compiled from this folder at build time (cmake/Shaders.cmake).
#include <cstdint>
#include <span>

namespace strata::shaders {

// The emission-absorption ray caster (ray_cast.comp).
std::span<const std::uint32_t> ray_cast();
// The bare sampling loop the ray caster is measured against (sampling_loop.comp).
std::span<const std::uint32_t> sampling_loop();
// Front-to-back compositing of partial images (composite.comp).
std::span<const std::uint32_t> composite();

}  // namespace strata::shaders
