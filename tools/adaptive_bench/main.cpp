// Adaptive sampling's numbers (docs/optics.md): frame time, samples and RMSE against the converged
// point reference for render.max_level 0 .. 3, at base steps of half and a quarter voxel.
// Usage: strata_adaptive_bench SCENE.json [SIZE [FRAMES [TOLERANCE [ERT]]]]. Prints one line per setting.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <strata/core/image_difference.hpp>
#include <strata/io/scene_file.hpp>
#include <strata/partition/sample_levels.hpp>
#include <strata/reference/reference_renderer.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/vk/instance.hpp>

using namespace strata;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENE.json [SIZE [FRAMES [TOLERANCE]]]\n", argv[0]);
    return 2;
  }
  Scene scene = load_scene_file(argv[1]);
  int size = argc > 2 ? std::atoi(argv[2]) : 256;
  int frames = argc > 3 ? std::atoi(argv[3]) : 3;
  scene.width = scene.height = size;
  if (argc > 4) scene.render.level_tolerance = std::atof(argv[4]);
  if (argc > 5) scene.render.ert_transmittance = std::atof(argv[5]);
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, size, size);
  vk::Instance instance(vk::InstanceCreateInfo{});
  vk::Device device(instance, 0);
  RayCaster caster(device, volume, scene.transfer_function);
  caster.set_sample_levels(volume);
  const double voxel = std::min({volume.spacing.x, volume.spacing.y, volume.spacing.z});
  const char* bases = std::getenv("BASES");  // "half" for 0.5 alone
  for (double base : {0.5, 0.25}) {
    if (bases != nullptr && base != 0.5) continue;
    RenderSettings settings = scene.render;
    settings.step = base * voxel;
    Image truth = render_reference(volume, scene.transfer_function, rays, size, size, converged_settings(volume, settings));
    for (int level = 0; level <= 3; ++level) {
      settings.max_level = level;
      std::vector<double> ms;
      FrameTimings t;
      Image image;
      for (int f = 0; f < frames + 1; ++f) {  // the first compiles the pipeline
        image = caster.render(rays, size, size, settings, &t);
        if (f > 0) ms.push_back(t.render_ms);
      }
      std::sort(ms.begin(), ms.end());
      ImageDifference d = image_difference(image, truth);
      std::printf("base %.2f voxel, max_level %d (in effect %d), tolerance %g: %.1f ms (median of %d), %llu samples, "
                  "rmse %.3g, max %.3g\n",
                  base, level, effective_max_level(settings, volume.spacing), settings.level_tolerance,
                  ms[ms.size() / 2], frames, (unsigned long long)t.samples, d.rmse, d.max_abs);
      std::fflush(stdout);
    }
  }
  return 0;
}
