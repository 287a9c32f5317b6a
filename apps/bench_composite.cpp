// strata bench composite: front-to-back "over" of K synthetic partial images on the CPU
// (composite_front_to_back) and on the GPU (GpuCompositor), against the host's own memory bandwidth
// measured in the same run. Compositing is bandwidth-bound, so GB/s of partial pixels read is the
// figure to compare with the streaming read.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "commands.hpp"
#include <strata/composite/composite.hpp>
#include <strata/render/gpu_compositor.hpp>
#include "render_report.hpp"
#include <strata/vk/device.hpp>
#include <strata/vk/instance.hpp>

namespace strata::app {
namespace {

struct CompositeBenchOptions {
  int width = 1024;
  int height = 1024;
  int repetitions = 7;
};

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

template <class Work>
double median_ms(int repetitions, Work&& work) {
  std::vector<double> ms;
  for (int i = 0; i < repetitions; ++i) {
    auto start = std::chrono::steady_clock::now();
    work();
    ms.push_back(elapsed_ms(start));
  }
  return median(ms);
}

// Random premultiplied pixels (colour <= alpha). Full rects cover the image; half rects are
// width/2 x height/2 at random places, so partials overlap partly, as brick footprints do.
std::vector<PartialImage> synthetic_partials(int count, int width, int height, bool half, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<PartialImage> partials;
  for (int k = 0; k < count; ++k) {
    Rect rect{0, 0, width, height};
    if (half) {
      rect.width = std::max(1, width / 2);
      rect.height = std::max(1, height / 2);
      rect.x = std::uniform_int_distribution<int>(0, width - rect.width)(rng);
      rect.y = std::uniform_int_distribution<int>(0, height - rect.height)(rng);
    }
    PartialImage p{k, rect, std::vector<glm::vec4>(rect.area())};
    for (glm::vec4& v : p.pixels) {
      float a = unit(rng);
      v = {unit(rng) * a, unit(rng) * a, unit(rng) * a, a};
    }
    partials.push_back(std::move(p));
  }
  return partials;
}

// Two threads each sum their half of a 512 MiB buffer (far beyond the caches): the DRAM read rate
// the compositor's reads compete for. Written first, so page faults stay out of the timing.
double host_read_gb_per_s(int repetitions) {
  const std::size_t words = (std::size_t(512) << 20) / sizeof(uint64_t);
  std::unique_ptr<uint64_t[]> buffer(new uint64_t[words]);
  std::iota(buffer.get(), buffer.get() + words, uint64_t(0));
  uint64_t sums[2] = {0, 0};
  double ms = median_ms(repetitions, [&] {
    std::vector<std::jthread> threads;
    for (int t = 0; t < 2; ++t)
      threads.emplace_back([&, t] {
        const uint64_t* begin = buffer.get() + words / 2 * std::size_t(t);
        sums[t] += std::accumulate(begin, begin + words / 2, uint64_t(0));
      });
  });
  volatile uint64_t sink = sums[0] + sums[1];  // keeps the reads from being optimized away
  (void)sink;
  return double(words * sizeof(uint64_t)) / (ms * 1e6);
}

void time_case(GpuCompositor& gpu, const CompositeBenchOptions& o, int count, bool half) {
  std::vector<PartialImage> partials = synthetic_partials(count, o.width, o.height, half, unsigned(count * 2 + half));
  std::vector<const PartialImage*> order;
  for (const PartialImage& p : partials) order.push_back(&p);
  double bytes = double(partial_bytes(order));
  // Into one image reused across repetitions, as the renderer does: a fresh 16 MB image would time
  // its page faults (1-2 GB/s on first write), not the compositor.
  Image reused;
  double cpu = median_ms(o.repetitions, [&] { composite_front_to_back(order, reused, o.width, o.height); });
  std::cout << "K=" << count << (half ? " half rects: " : " full rects: ") << bytes / 1e6 << " MB read; cpu "
            << cpu << " ms, " << bytes / (cpu * 1e6) << " GB/s; gpu ";
  try {
    double gpu_ms = median_ms(o.repetitions, [&] { gpu.composite(order, o.width, o.height); });
    std::cout << gpu_ms << " ms, " << bytes / (gpu_ms * 1e6) << " GB/s\n";
  } catch (const std::runtime_error& e) {  // beyond the device's buffer limit: the CPU path only
    std::cout << "-- (" << e.what() << ")\n";
  }
}

int run_composite_bench(const CompositeBenchOptions& options) {
  vk::Instance instance;
  vk::Device device(instance, 0);
  GpuCompositor gpu(device);  // pays the shader compile before any timing
  std::cout << std::fixed << std::setprecision(3) << "device: " << device.name() << "\n"
            << "image " << options.width << "x" << options.height << ", RGBA32F, median of " << options.repetitions
            << " repetitions; cpu: composite_front_to_back, " << std::max(1u, std::thread::hardware_concurrency())
            << " threads; gpu: GpuCompositor, upload and read-back included\n"
            << "host streaming read, 2 threads: " << host_read_gb_per_s(options.repetitions) << " GB/s\n";
  for (bool half : {false, true})
    for (int count : {2, 4, 8}) time_case(gpu, options, count, half);
  return validation_exit_code(instance);
}

}  // namespace

// Registered by add_bench_command (bench_command.cpp) as `bench composite`.
Command add_bench_composite(CLI::App& bench) {
  auto options = std::make_shared<CompositeBenchOptions>();
  CLI::App* sub = bench.add_subcommand(
      "composite", "Front-to-back compositing of 2, 4 and 8 synthetic partials: CPU, GPU and host bandwidth");
  sub->add_option("--width", options->width, "Image width")->check(CLI::Range(1, 16384));
  sub->add_option("--height", options->height, "Image height")->check(CLI::Range(1, 16384));
  sub->add_option("--repetitions", options->repetitions, "Timed runs of each case")->check(CLI::Range(1, 1000));
  return {sub, [options] { return run_composite_bench(*options); }};
}

}  // namespace strata::app
