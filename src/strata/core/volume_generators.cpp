#include "strata/core/volume_generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <thread>
#include <vector>

#include "strata/core/host_memory.hpp"

namespace strata {

namespace {

template <class T>
void store_as(std::byte* dst, T value) {
  std::memcpy(dst, &value, sizeof(T));
}

// Rounds to the nearest code so that Volume::normalized gives v back within half a quantum.
void store(std::byte* dst, VoxelType type, double v) {
  v = std::clamp(v, 0.0, 1.0);
  switch (type) {
    case VoxelType::uint8: store_as(dst, std::uint8_t(std::lround(v * 255.0))); return;
    case VoxelType::int8: store_as(dst, std::int8_t(std::lround(v * 255.0) - 128)); return;
    case VoxelType::uint16: store_as(dst, std::uint16_t(std::lround(v * 65535.0))); return;
    case VoxelType::int16: store_as(dst, std::int16_t(std::lround(v * 65535.0) - 32768)); return;
    case VoxelType::float32: store_as(dst, float(v)); return;
  }
}

// Fills the volume with signal(i, j, k), z-slices split over the hardware threads: a 256^3
// Marschner-Lobb volume takes seconds on one core.
template <class Signal>
void fill(Volume& volume, const Signal& signal) {
  const int nz = volume.dims.z;
  const std::size_t size = voxel_size(volume.type);
  const std::size_t slice = std::size_t(volume.dims.x) * std::size_t(volume.dims.y);
  auto fill_slices = [&](int z0, int z1) {
    for (int k = z0; k < z1; ++k) {
      std::byte* dst = volume.data.data() + std::size_t(k) * slice * size;
      for (int j = 0; j < volume.dims.y; ++j) {
        for (int i = 0; i < volume.dims.x; ++i, dst += size) store(dst, volume.type, signal(i, j, k));
      }
    }
  };
  int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, nz);
  std::vector<std::jthread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(fill_slices, nz * t / threads, nz * (t + 1) / threads);
  fill_slices(0, nz / threads);
}

constexpr double ml_alpha = 0.25;

double ml_axial(double z) { return 1.0 - std::sin(std::numbers::pi * z / 2.0); }

double ml_radial(double x, double y) {
  constexpr double pi = std::numbers::pi;
  constexpr double f_m = 6.0;
  double r = std::sqrt(x * x + y * y);
  double rho = std::cos(2.0 * pi * f_m * std::cos(pi * r / 2.0));
  return ml_alpha * (1.0 + rho);
}

double ml_combine(double axial, double radial) { return (axial + radial) / (2.0 * (1.0 + ml_alpha)); }

void check_size(const VolumeSource& source) {
  if (std::string problem = dims_problem(source.dims, source.type); !problem.empty())
    throw InputError("generated volume: " + problem);
  const glm::ivec3& d = source.dims;
  std::string dims = std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
  require_host_memory(volume_bytes(d, source.type), "volume.dims", dims + " voxels of " + to_string(source.type));
}

Volume empty_volume(const VolumeSource& source, glm::dvec3 spacing) {
  Volume volume;
  volume.dims = source.dims;
  volume.spacing = spacing;
  volume.type = source.type;
  volume.value_range = {0.0, 1.0};
  volume.data.resize(volume.voxel_count() * voxel_size(source.type));
  return volume;
}

double centre_coordinate(int i, int n) { return -1.0 + 2.0 * (i + 0.5) / n; }

void fill_marschner_lobb(Volume& volume) {
  // The signal is a sum of a z term and an (x, y) term, so both are tabulated once instead of
  // evaluating cos(cos()) per voxel; the sum is the same arithmetic as marschner_lobb(), bit for bit.
  const glm::ivec3 dims = volume.dims;
  std::vector<double> axial(std::size_t(dims.z)), radial(std::size_t(dims.x) * std::size_t(dims.y));
  for (int k = 0; k < dims.z; ++k) axial[std::size_t(k)] = ml_axial(centre_coordinate(k, dims.z));
  for (int j = 0; j < dims.y; ++j) {
    for (int i = 0; i < dims.x; ++i) {
      radial[std::size_t(i) + std::size_t(dims.x) * std::size_t(j)] =
          ml_radial(centre_coordinate(i, dims.x), centre_coordinate(j, dims.y));
    }
  }
  fill(volume, [&](int i, int j, int k) {
    return ml_combine(axial[std::size_t(k)], radial[std::size_t(i) + std::size_t(dims.x) * std::size_t(j)]);
  });
}

void fill_sphere(Volume& volume, const VolumeSource& source) {
  glm::dvec3 spacing = volume.spacing;
  glm::dvec3 half_extent = 0.5 * volume.extent();
  double radius = source.radius > 0.0 ? source.radius
                                       : 0.4 * std::min({volume.extent().x, volume.extent().y, volume.extent().z});
  double inside = source.value_inside, outside = source.value_outside;
  fill(volume, [=](int i, int j, int k) {
    glm::dvec3 p = (glm::dvec3(i, j, k) + 0.5) * spacing - half_extent;
    return glm::dot(p, p) <= radius * radius ? inside : outside;
  });
}

}  // namespace

double blobs(glm::dvec3 p, double phase) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    double a = two_pi * (phase + i / 3.0);
    glm::dvec3 centre(0.5 * std::cos(a), 0.5 * std::sin(a), 0.4 * std::sin(2.0 * a));
    double radius = 0.22 * (1.0 + 0.3 * std::sin(a));
    glm::dvec3 d = p - centre;
    sum += std::exp(-glm::dot(d, d) / (2.0 * radius * radius));
  }
  return std::min(sum, 1.0);
}

double marschner_lobb(double x, double y, double z) { return ml_combine(ml_axial(z), ml_radial(x, y)); }

Volume generate_volume(const VolumeSource& source, glm::dvec3 spacing, int step) {
  if (!source.generator) throw InputError("generate_volume: the volume source has no generator");
  check_size(source);
  Volume volume = empty_volume(source, spacing);
  switch (*source.generator) {
    case Generator::marschner_lobb: fill_marschner_lobb(volume); break;
    case Generator::constant: {
      double value = source.value;
      fill(volume, [value](int, int, int) { return value; });
      break;
    }
    case Generator::sphere: fill_sphere(volume, source); break;
    case Generator::blobs: {
      const glm::ivec3 d = volume.dims;
      const double phase = double(step) / double(source.steps);
      fill(volume, [d, phase](int i, int j, int k) {
        return blobs({centre_coordinate(i, d.x), centre_coordinate(j, d.y), centre_coordinate(k, d.z)}, phase);
      });
      break;
    }
  }
  return volume;
}

}  // namespace strata
