// strata bench sampling-loop: the ray caster's sample rate against the bare texture-sampling loop on
// the same rays and lattice, frames interleaved so both see the same machine load.
#include <iomanip>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "number_flags.hpp"
#include "render_report.hpp"
#include <strata/core/scene.hpp>
#include <strata/render/ray_caster.hpp>
#include <strata/io/scene_file.hpp>

namespace strata::app {
namespace {

struct BenchOptions {
  std::string scene;
  int frames = 5;
  std::optional<double> ert_transmittance;
};

struct Rate {
  std::vector<double> ms;
  uint64_t samples = 0;
  double samples_per_second() const { return double(samples) / (median(ms) * 1e-3); }
};

void time_frame(RayCaster& caster, const Scene& scene, const CameraRays& rays, Rate& rate) {
  FrameTimings timings;
  caster.render(rays, scene.width, scene.height, scene.render, &timings);
  rate.ms.push_back(timings.render_ms);
  rate.samples = timings.samples;
}

int run_sampling_bench(const BenchOptions& options) {
  Scene scene = options.scene.empty() ? default_scene() : load_scene_file(options.scene);
  if (options.ert_transmittance) scene.render.ert_transmittance = *options.ert_transmittance;
  // The cost of a sample is measured: the ray caster takes every sample the loop takes.
  scene.render.skipping = false;
  Volume volume = make_volume(scene);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  vk::Instance instance;
  vk::Device device(instance, 0);
  // The loop on the data's own format (R8 for 8-bit data) is the baseline; the loop on the format
  // the ray caster stores (R16 for 8-bit data, see VolumeStorage) shows what the storage costs.
  RayCaster bare(device, volume, scene.transfer_function, RayCastProgram::sampling_loop, VolumeStorage::native);
  RayCaster bare_stored(device, volume, scene.transfer_function, RayCastProgram::sampling_loop);
  RayCaster full(device, volume, scene.transfer_function, RayCastProgram::emission_absorption);
  Rate bare_rate, stored_rate, full_rate;
  for (int i = 0; i < options.frames; ++i) {
    time_frame(bare, scene, rays, bare_rate);
    time_frame(bare_stored, scene, rays, stored_rate);
    time_frame(full, scene, rays, full_rate);
  }
  std::cout << std::fixed << std::setprecision(3) << "device: " << device.name() << "\n"
            << "scene: " << (options.scene.empty() ? "<built-in>" : options.scene) << ", " << scene.width << "x"
            << scene.height << ", step " << scene.render.step << ", median of " << options.frames << " frames\n"
            << "sampling loop, native format: " << median(bare_rate.ms) << " ms, " << bare_rate.samples / 1e6
            << " M samples, " << bare_rate.samples_per_second() / 1e9 << " G samples/s\n"
            << "sampling loop, stored format: " << median(stored_rate.ms) << " ms, " << stored_rate.samples / 1e6
            << " M samples, " << stored_rate.samples_per_second() / 1e9 << " G samples/s\n"
            << "ray caster:                   " << median(full_rate.ms) << " ms, " << full_rate.samples / 1e6 << " M samples, "
            << full_rate.samples_per_second() / 1e9 << " G samples/s\n"
            << "ray caster / sampling loop, native format (samples per second): "
            << full_rate.samples_per_second() / bare_rate.samples_per_second() << "\n"
            << "ray caster / sampling loop, stored format (samples per second): "
            << full_rate.samples_per_second() / stored_rate.samples_per_second() << "\n";
  return validation_exit_code(instance);
}

}  // namespace

// `bench composite`, in bench_composite.cpp.
Command add_bench_composite(CLI::App& bench);
// `bench composite-ranks`, in bench_composite_ranks.cpp.
Command add_bench_composite_ranks(CLI::App& bench);
// `bench composite-model`, in bench_composite_model.cpp.
Command add_bench_composite_model(CLI::App& bench);
// `bench sweep`, in bench_sweep.cpp.
Command add_bench_sweep(CLI::App& bench);
// `bench residency`, in bench_residency.cpp.
Command add_bench_residency(CLI::App& bench);

Command add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", "Benchmarks that print numbers");
  sub->require_subcommand(1);
  CLI::App* sampling = sub->add_subcommand(
      "sampling-loop", "Ray caster sample rate against the bare 3D-texture sampling loop on the same rays");
  sampling->add_option("--scene", options->scene, "Scene file; default: the built-in scene")->check(CLI::ExistingFile);
  sampling->add_option("--ert-transmittance", options->ert_transmittance,
                       "Override the scene's early termination (0: off, the same samples as the loop)")
      ->check(finite_in(0.0, 1.0, true));
  sampling->add_option("--frames", options->frames, "Timed frames of each program")->check(CLI::Range(1, 1000));
  Command composite = add_bench_composite(*sub);
  Command ranks = add_bench_composite_ranks(*sub);
  Command model = add_bench_composite_model(*sub);
  Command sweep = add_bench_sweep(*sub);
  Command residency = add_bench_residency(*sub);
  return {sub, [options, composite, ranks, model, sweep, residency] {
            if (ranks.subcommand->parsed()) return ranks.run();
            if (model.subcommand->parsed()) return model.run();
            if (residency.subcommand->parsed()) return residency.run();
            if (sweep.subcommand->parsed()) return sweep.run();
            return composite.subcommand->parsed() ? composite.run() : run_sampling_bench(*options);
          }};
}

}  // namespace strata::app
