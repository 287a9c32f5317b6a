#include "strata/partition/sample_levels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "strata/core/errors.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/shaders/optics.h"
#include "strata/shaders/ray_cast_params.h"

namespace strata {
namespace {

constexpr int kCell = STRATA_MACRO_CELL_SIZE;


std::size_t cell_index(glm::ivec3 c, glm::ivec3 cells) {
  return (std::size_t(c.z) * std::size_t(cells.y) + std::size_t(c.y)) * std::size_t(cells.x) + std::size_t(c.x);
}

// Per base cell: the least and greatest normalized value of its voxels and the largest neighbour
// difference over spacing, max over axes, of the pairs starting in it.
struct CellStats {
  std::vector<double> lo, hi, slope;
};

template <class T>
void scan(const Volume& volume, glm::ivec3 cells, CellStats& stats) {
  const T* data = reinterpret_cast<const T*>(volume.voxels().data());
  const ValueMap map = volume.value_map();
  const glm::ivec3 n = volume.dims;
  const std::size_t sx = 1, sy = std::size_t(n.x), sz = std::size_t(n.x) * std::size_t(n.y);
  const glm::dvec3 inverse = 1.0 / volume.spacing;
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y) {
      const std::size_t row = std::size_t(z) * sz + std::size_t(y) * sy;
      const std::size_t cell_row = cell_index({0, y / kCell, z / kCell}, cells);
      for (int x = 0; x < n.x; ++x) {
        const std::size_t i = row + std::size_t(x);
        const double v = map(double(data[i]));
        double slope = 0.0;
        if (x + 1 < n.x) slope = std::max(slope, std::abs(map(double(data[i + sx])) - v) * inverse.x);
        if (y + 1 < n.y) slope = std::max(slope, std::abs(map(double(data[i + sy])) - v) * inverse.y);
        if (z + 1 < n.z) slope = std::max(slope, std::abs(map(double(data[i + sz])) - v) * inverse.z);
        if (!std::isfinite(v)) slope = std::numeric_limits<double>::infinity();
        const std::size_t c = cell_row + std::size_t(x / kCell);
        stats.lo[c] = std::min(stats.lo[c], v);
        stats.hi[c] = std::max(stats.hi[c], v);
        stats.slope[c] = std::max(stats.slope[c], slope);
      }
    }
}

// Each cell's value replaced by the extreme over it and its neighbours along every axis (26 + 1).
template <class Pick>
std::vector<double> dilate(std::vector<double> values, glm::ivec3 cells, Pick pick) {
  for (int a = 0; a < 3; ++a) {
    std::vector<double> out(values.size());
    for (int z = 0; z < cells.z; ++z)
      for (int y = 0; y < cells.y; ++y)
        for (int x = 0; x < cells.x; ++x) {
          glm::ivec3 c(x, y, z);
          double v = values[cell_index(c, cells)];
          for (int d = -1; d <= 1; d += 2) {
            glm::ivec3 n = c;
            n[a] += d;
            if (n[a] >= 0 && n[a] < cells[a]) v = pick(v, values[cell_index(n, cells)]);
          }
          out[cell_index(c, cells)] = v;
        }
    values = std::move(out);
  }
  return values;
}

}  // namespace

glm::dvec3 level_from_world(const Volume& volume) { return 1.0 / (double(kCell) * volume.spacing); }

SampleLevelGrid sample_level_grid(const Volume& volume, const TransferFunction& transfer_function) {
  if (volume.held_dims() != volume.dims || volume.data_lo != glm::ivec3(0))
    throw InputError("render.max_level: adaptive sampling needs every voxel of the volume on each renderer (its "
                     "level grid is global); this one holds only a box of them");
  SampleLevelGrid grid;
  grid.cells = glm::max((volume.dims + kCell - 1) / kCell, glm::ivec3(1));
  const std::size_t count = std::size_t(grid.cells.x) * std::size_t(grid.cells.y) * std::size_t(grid.cells.z);
  const double inf = std::numeric_limits<double>::infinity();
  CellStats stats{std::vector<double>(count, inf), std::vector<double>(count, -inf), std::vector<double>(count, 0.0)};
  switch (volume.type) {
    case VoxelType::uint8: scan<uint8_t>(volume, grid.cells, stats); break;
    case VoxelType::int8: scan<int8_t>(volume, grid.cells, stats); break;
    case VoxelType::uint16: scan<uint16_t>(volume, grid.cells, stats); break;
    case VoxelType::int16: scan<int16_t>(volume, grid.cells, stats); break;
    case VoxelType::float32: scan<float>(volume, grid.cells, stats); break;
  }
  auto lesser = [](double a, double b) { return std::min(a, b); };
  auto greater = [](double a, double b) { return std::max(a, b); };
  std::vector<double> lo = dilate(std::move(stats.lo), grid.cells, lesser);
  std::vector<double> hi = dilate(std::move(stats.hi), grid.cells, greater);
  std::vector<double> slope = dilate(std::move(stats.slope), grid.cells, greater);

  // The GPU's table, as transfer_function_at reads it: texels floor(x) and floor(x) + 1 at x = v (n - 1),
  // with a texel of margin for float rounding.
  const int n = transfer_table_size(transfer_function);
  const std::vector<glm::vec4> table = transfer_function.table(n);
  grid.rates.resize(count);
  for (std::size_t c = 0; c < count; ++c) {
    if (!(slope[c] > 0.0)) {  // constant over the dilated cell: sigma and colour are constant too
      grid.rates[c] = glm::vec2(0.0f);
      continue;
    }
    if (!std::isfinite(slope[c]) || !std::isfinite(lo[c]) || !std::isfinite(hi[c])) {
      grid.rates[c] = glm::vec2(std::numeric_limits<float>::max());
      continue;
    }
    const double x_lo = std::clamp(lo[c], 0.0, 1.0) * (n - 1), x_hi = std::clamp(hi[c], 0.0, 1.0) * (n - 1);
    const int first = std::max(int(std::floor(x_lo)) - 1, 0), last = std::min(int(std::floor(x_hi)) + 2, n - 1);
    double table_slope = 0.0, sigma_max = 0.0;
    for (int i = first; i <= last; ++i) {
      const glm::dvec4 t(table[std::size_t(i)]);
      sigma_max = std::max(sigma_max, t.w);
      if (i == last) break;
      const glm::dvec4 u(table[std::size_t(i) + 1]);
      const glm::dvec3 emission_change = glm::abs(glm::dvec3(u) * u.w - glm::dvec3(t) * t.w);
      table_slope = std::max({table_slope, std::abs(u.w - t.w), emission_change.x, emission_change.y, emission_change.z});
    }
    table_slope *= double(n - 1);  // per unit of normalized value
    const double rate = std::sqrt(3.0) * slope[c] * table_slope;
    const double most = double(std::numeric_limits<float>::max());
    // A range that reads only texels of sigma 0 is transparent: any level.
    grid.rates[c] = sigma_max == 0.0 ? glm::vec2(0.0f) : glm::vec2(float(std::min(rate, most)), float(std::min(sigma_max, most)));
  }
  return grid;
}

int sample_level(const SampleLevelGrid& grid, glm::ivec3 cell, const RenderSettings& settings, glm::dvec3 spacing) {
  glm::vec2 r = grid.at(cell);
  return int(shared::adaptive_level<float>(r.x, r.y, float(settings.step), float(effective_max_level(settings, spacing)),
                                           float(settings.level_tolerance)));
}

}  // namespace strata
