// Renders a volume that the application owns (a float array, borrowed: not copied) with a transfer
// function and a camera given in code, on two logical devices, and writes the image as an EXR.
//   render_array [out.exr]
#include <cmath>
#include <cstdio>
#include <vector>

#include <strata/strata.hpp>

int main(int argc, char** argv) try {
  const char* out = argc > 1 ? argv[1] : "render_array.exr";
  // A field the application computed: a shell of radius 0.6, 64^3 voxels, x fastest.
  const int n = 64;
  std::vector<float> field(std::size_t(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::dvec3 p = (glm::dvec3(x, y, z) + 0.5) / double(n) * 2.0 - 1.0;
        field[(std::size_t(z) * n + y) * n + x] = float(std::exp(-40.0 * std::pow(glm::length(p) - 0.6, 2.0)));
      }
  const strata::Volume volume =
      strata::borrow_volume(field.data(), {n, n, n}, strata::VoxelType::float32, glm::dvec3(2.0 / n), {0.0, 1.0});

  // Values v in [0, 1]: clear below 0.3, orange with extinction 8 per world unit at the shell.
  const strata::TransferFunction transfer_function({{0.0, {0.0, 0.0, 0.0}, 0.0},
                                                    {0.3, {0.0, 0.0, 0.0}, 0.0},
                                                    {1.0, {1.0, 0.55, 0.2}, 8.0}});
  strata::View view;
  view.camera.eye = {1.8, -3.2, 1.4};
  view.camera.target = {0.0, 0.0, 0.0};
  view.width = view.height = 256;
  view.settings.step = 0.5 * (2.0 / n);  // half a voxel

  strata::vk::Instance instance;
  strata::RendererOptions options;
  options.devices = 2;  // two logical devices, each with its bricks; lavapipe gives as many as asked
  options.settings = view.settings;
  strata::Renderer renderer(instance, volume, transfer_function, options);
  const strata::Frame frame = renderer.render(view);

  strata::write_exr(frame.eyes[0], out);  // linear, premultiplied RGBA32F
  std::printf("strata %s: %dx%d on %d devices, %d bricks, %.1f ms, %llu samples; wrote %s\n",
              strata::version().c_str(), view.width, view.height, options.devices,
              int(renderer.devices().partition().bricks().size()), frame.stats.render_ms + frame.stats.composite_ms,
              static_cast<unsigned long long>(frame.stats.samples), out);
  return 0;
} catch (const strata::InputError& e) {
  std::fprintf(stderr, "render_array: %s\n", e.what());
  return 2;
} catch (const std::exception& e) {
  std::fprintf(stderr, "render_array: %s\n", e.what());
  return 1;
}
