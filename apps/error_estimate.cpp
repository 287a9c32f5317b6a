#include "error_estimate.hpp"

#include <chrono>

#include <strata/render/ray_caster.hpp>

namespace strata::app {

StepErrorRecord estimate_render_step_error(const vk::Instance& instance, const Scene& scene, const Volume& volume,
                                           const CameraRays& rays, const Image& full) {
  auto start = std::chrono::steady_clock::now();
  vk::Device device(instance, 0);
  RayCaster caster(device, volume, scene.transfer_function);
  RenderSettings half = scene.render;
  half.step *= 0.5;
  Rect tile = centred_tile(scene.width, scene.height);
  PartialImage tile_image = caster.render_partial(0, rays, scene.width, scene.height, tile, half);
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return {estimate_step_error(full, tile_image), half.step, ms};
}

}  // namespace strata::app
