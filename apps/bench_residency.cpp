// strata bench residency: playback of a time-varying volume under each residency mode, on the same
// steps, with the modes interleaved over several runs: frames per second, upload throughput, how long
// the compute queue waited on uploads per frame, and the overlap fraction
// (t_stream - t_async) / t_upload, where t_upload is the time stream mode spends uploading.
// The steps are raw files written once from the blobs generator and read back from the page cache,
// as a simulation's output would be.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <unistd.h>

#include "commands.hpp"
#include <strata/render/multi_device_renderer.hpp>
#include "render_report.hpp"
#include <strata/core/volume_generators.hpp>
#include <strata/io/volume_sequence.hpp>
#include <strata/vk/instance.hpp>
#include <strata/io/scene_file.hpp>

namespace strata::app {
namespace {

struct ResidencyBenchOptions {
  int dims = 256;
  int steps = 16;
  int size = 512;
  int devices = 1;
  int prefetch = 2;
  int runs = 3;
  std::string folder;  // where the step files go; default: a temporary folder, removed afterwards
  bool quiet = false;
};

Scene bench_scene(const ResidencyBenchOptions& options, const std::filesystem::path& folder) {
  Scene scene;
  scene.volume.files = folder / "t%03d.raw";
  scene.volume.file_steps = {0, options.steps - 1};
  scene.volume.steps = options.steps;
  scene.volume.dims = glm::ivec3(options.dims);
  scene.spacing = glm::dvec3(2.0 / options.dims);
  scene.transfer_function = TransferFunction({{0.0, glm::dvec3(0.0), 0.0},
                                              {0.15, glm::dvec3(0.2, 0.4, 1.0), 0.0},
                                              {1.0, glm::dvec3(1.0, 0.9, 0.6), 14.0}});
  scene.camera.eye = {3.2, -2.4, 2.0};
  scene.width = scene.height = options.size;
  scene.render.step = 0.5 * scene.spacing.x;
  return scene;
}

void write_steps(const ResidencyBenchOptions& options, const Scene& scene) {
  VolumeSource blobs;
  blobs.generator = Generator::blobs;
  blobs.dims = scene.volume.dims;
  blobs.steps = options.steps;
  for (int t = 0; t < options.steps; ++t) {
    std::filesystem::path file = step_file(scene.volume, t);
    if (std::filesystem::exists(file) && std::filesystem::file_size(file) == volume_bytes(blobs.dims, VoxelType::uint8))
      continue;
    Volume volume = generate_volume(blobs, scene.spacing, t);
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(volume.voxels().data()),
                                                std::streamsize(volume.voxels().size()));
  }
}

struct Playback {
  double total_ms = 0.0;            // the second pass over every step
  std::vector<double> wait_ms;      // per frame: the compute queue waited on uploads
  std::vector<double> render_ms;    // per frame
  double uploaded_bytes = 0.0;      // during the timed pass
  int slots = 0;
  std::vector<std::string> queues;  // which queue uploaded, per device
};

// Plays every step twice; the second pass is timed (the first fills what the mode keeps resident).
Playback play(const vk::Instance& instance, const VolumeSequence& sequence, const Scene& scene,
              const ResidencyBenchOptions& options, Residency mode) {
  MultiDeviceOptions devices;
  devices.devices = options.devices;
  devices.residency = mode;
  devices.prefetch = options.prefetch;
  MultiDeviceRenderer renderer(instance, sequence, scene.transfer_function, devices);
  CameraRays rays = camera_rays(scene.camera, scene.width, scene.height);
  std::vector<int> steps;
  for (int t = 0; t < sequence.steps(); ++t) steps.push_back(t);
  Playback result;
  result.slots = renderer.residency().slots;
  result.queues = renderer.transfer_queue_descriptions();
  renderer.render_steps(steps, std::span(&rays, 1), scene.width, scene.height, scene.render);
  auto start = std::chrono::steady_clock::now();
  renderer.render_steps(steps, std::span(&rays, 1), scene.width, scene.height, scene.render,
                        [&](std::size_t, MultiDeviceFrame&& frame) {
                          result.wait_ms.push_back(frame.upload_wait_ms);
                          result.render_ms.push_back(frame.render_ms);
                          result.uploaded_bytes += double(frame.uploaded_bytes);
                        });
  result.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

double sum(const std::vector<double>& values) {
  double s = 0.0;
  for (double v : values) s += v;
  return s;
}

int run_residency_bench(const ResidencyBenchOptions& options) {
  bool temporary = options.folder.empty();
  std::filesystem::path folder = temporary ? std::filesystem::temp_directory_path() /
                                                 ("strata-bench-residency-" + std::to_string(getpid()))
                                           : std::filesystem::path(options.folder);
  std::filesystem::create_directories(folder);
  Scene scene = bench_scene(options, folder);
  if (!options.quiet) std::cerr << "strata: writing " << options.steps << " steps to " << folder << "\n";
  write_steps(options, scene);
  VolumeSequence sequence(scene);
  vk::Instance instance;
  const std::vector<Residency> modes = {Residency::stream, Residency::async, Residency::cache};
  std::map<Residency, std::vector<Playback>> runs;
  for (int run = 0; run < options.runs; ++run)
    for (Residency mode : modes) {
      runs[mode].push_back(play(instance, sequence, scene, options, mode));
      if (!options.quiet) std::cerr << "\rrun " << run + 1 << "/" << options.runs << " " << to_string(mode) << "   ";
    }
  if (!options.quiet) std::cerr << "\n";

  // Per run: stream's upload time is its whole wait; the overlap compares stream and async of that run.
  std::vector<double> overlap, gbps;
  for (int run = 0; run < options.runs; ++run) {
    const Playback& stream = runs[Residency::stream][std::size_t(run)];
    const Playback& async = runs[Residency::async][std::size_t(run)];
    double upload_ms = sum(stream.wait_ms);
    overlap.push_back(upload_ms > 0 ? (stream.total_ms - async.total_ms) / upload_ms : 0.0);
    gbps.push_back(upload_ms > 0 ? stream.uploaded_bytes / (upload_ms * 1e-3) / 1e9 : 0.0);
  }
  std::cout << "residency playback: " << options.steps << " steps of " << options.dims << "^3 uint8 (R16 on the device), "
            << options.size << "x" << options.size << ", " << options.devices << " device(s), medians of "
            << options.runs << " interleaved runs\n";
  std::cout << std::left << std::setw(8) << "mode" << std::right << std::setw(7) << "slots" << std::setw(10) << "fps"
            << std::setw(12) << "frame ms" << std::setw(12) << "render ms" << std::setw(14) << "wait ms/frame"
            << std::setw(14) << "uploaded MB" << "\n";
  std::cout << std::fixed << std::setprecision(2);
  for (Residency mode : modes) {
    std::vector<double> fps, frame, render, wait, mb;
    for (const Playback& p : runs[mode]) {
      fps.push_back(1e3 * options.steps / p.total_ms);
      frame.push_back(p.total_ms / options.steps);
      render.push_back(median(p.render_ms));
      wait.push_back(median(p.wait_ms));
      mb.push_back(p.uploaded_bytes / 1e6);
    }
    std::cout << std::left << std::setw(8) << to_string(mode) << std::right << std::setw(7) << runs[mode][0].slots
              << std::setw(10) << median(fps) << std::setw(12) << median(frame) << std::setw(12) << median(render)
              << std::setw(14) << median(wait) << std::setw(14) << median(mb) << "\n";
  }
  std::cout << "upload (stream: read, stage, copy): " << median(gbps) << " GB/s\n";
  std::cout << "overlap (t_stream - t_async) / t_upload: " << median(overlap) << " (runs:";
  for (double o : overlap) std::cout << " " << o;
  std::cout << ")\n";
  for (const std::string& line : runs[Residency::stream].front().queues) std::cout << line << "\n";
  if (temporary) std::filesystem::remove_all(folder);
  return validation_exit_code(instance);
}

}  // namespace

Command add_bench_residency(CLI::App& bench) {
  auto options = std::make_shared<ResidencyBenchOptions>();
  CLI::App* sub = bench.add_subcommand(
      "residency", "Time-varying playback under cache, stream and async: fps, upload GB/s, waits, overlap");
  sub->add_option("--dims", options->dims, "Voxels per axis of each step")->check(CLI::Range(8, 1024));
  sub->add_option("--steps", options->steps, "Time steps")->check(CLI::Range(2, 1000));
  sub->add_option("--size", options->size, "Square image size")->check(CLI::Range(8, 8192));
  sub->add_option("--devices", options->devices, "Logical devices")->check(CLI::Range(1, 64));
  sub->add_option("--prefetch", options->prefetch, "async: steps uploaded ahead")->check(CLI::Range(1, 64));
  sub->add_option("--runs", options->runs, "Interleaved runs of every mode")->check(CLI::Range(1, 100));
  sub->add_option("--folder", options->folder, "Keep the step files here (reused when present)");
  sub->add_flag("--quiet", options->quiet, "Print only the results");
  return {sub, [options] { return run_residency_bench(*options); }};
}

}  // namespace strata::app
