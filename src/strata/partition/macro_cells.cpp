#include "strata/partition/macro_cells.hpp"


#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace strata {
namespace {

// The voxels [first, last] samples in cell c read with either filter, clamped to n voxels.
std::pair<int, int> cell_voxels(int c, int n) {
  return {std::max(c * kMacroCellSize - 2, 0), std::min((c + 1) * kMacroCellSize + 1, n - 1)};
}

// Raw voxel values of one type as ordered keys: min/max run on the stored values, and only the cells'
// extremes are mapped to normalized values (every mapping is increasing).
template <class T>
struct Ranges {
  std::vector<T> lo, hi;
};

std::size_t linear(glm::ivec3 p, glm::ivec3 stride) { return std::size_t(p.x * stride.x + p.y * stride.y + p.z * stride.z); }

// One separable pass: reduces axis `axis` of a box of `in_dims` (x fastest) to its macro cells.
template <class T>
Ranges<T> reduce_axis(const Ranges<T>& in, glm::ivec3 in_dims, int axis) {
  glm::ivec3 out_dims = in_dims;
  out_dims[axis] = macro_cells(in_dims[axis]);
  std::size_t count = std::size_t(out_dims.x) * std::size_t(out_dims.y) * std::size_t(out_dims.z);
  Ranges<T> out{std::vector<T>(count), std::vector<T>(count)};
  glm::ivec3 stride_in(1, in_dims.x, in_dims.x * in_dims.y), stride_out(1, out_dims.x, out_dims.x * out_dims.y);
  glm::ivec3 q(0);
  for (q.z = 0; q.z < out_dims.z; ++q.z)
    for (q.y = 0; q.y < out_dims.y; ++q.y)
      for (q.x = 0; q.x < out_dims.x; ++q.x) {
        auto [first, last] = cell_voxels(q[axis], in_dims[axis]);
        glm::ivec3 p = q;
        p[axis] = first;
        std::size_t i = linear(p, stride_in);
        T lo = in.lo[i], hi = in.hi[i];
        for (int v = first + 1; v <= last; ++v) {
          i += std::size_t(stride_in[axis]);
          lo = std::min(lo, in.lo[i]);
          hi = std::max(hi, in.hi[i]);
        }
        std::size_t o = linear(q, stride_out);
        out.lo[o] = lo;
        out.hi[o] = hi;
      }
  return out;
}

// The resident box's raw values, x reduced in the same pass as the copy. Non-finite floats become
// -inf / +inf so that their cells are never called empty.
template <class T>
Ranges<T> reduce_x(const Volume& volume, const BrickRegion& region) {
  glm::ivec3 size = region.resident_hi - region.resident_lo;
  int cells_x = macro_cells(size.x);
  std::size_t count = std::size_t(cells_x) * std::size_t(size.y) * std::size_t(size.z);
  Ranges<T> out{std::vector<T>(count), std::vector<T>(count)};
  std::vector<T> row(std::size_t(size.x));
  std::size_t o = 0;
  for (int z = region.resident_lo.z; z < region.resident_hi.z; ++z)
    for (int y = region.resident_lo.y; y < region.resident_hi.y; ++y) {
      std::size_t index = volume.index(std::size_t(region.resident_lo.x), std::size_t(y), std::size_t(z));
      std::memcpy(row.data(), volume.voxels().data() + index * sizeof(T), row.size() * sizeof(T));
      for (int c = 0; c < cells_x; ++c, ++o) {
        auto [first, last] = cell_voxels(c, size.x);
        T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
        for (int x = first; x <= last; ++x) {
          T v = row[std::size_t(x)];
          if constexpr (std::is_floating_point_v<T>) {
            if (!std::isfinite(v)) { lo = -std::numeric_limits<T>::infinity(); hi = -lo; continue; }
          }
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        out.lo[o] = lo;
        out.hi[o] = hi;
      }
    }
  return out;
}

template <class T>
MacroCellGrid ranges_typed(const Volume& volume, const BrickRegion& region) {
  glm::ivec3 size = region.resident_hi - region.resident_lo;
  Ranges<T> r = reduce_x<T>(volume, region);
  glm::ivec3 dims(macro_cells(size.x), size.y, size.z);
  r = reduce_axis(r, dims, 1);
  dims.y = macro_cells(size.y);
  r = reduce_axis(r, dims, 2);
  MacroCellGrid grid{macro_cells(size), std::vector<double>(r.lo.size()), std::vector<double>(r.hi.size()),
                     std::vector<std::uint8_t>(r.lo.size())};
  // The texel 0 is raw 0, except int16, stored with the sign bit flipped. The shader maps it to
  // 0 * scale + offset, which is the float offset itself.
  const T zero_raw = std::is_same_v<T, int16_t> ? T(std::numeric_limits<int16_t>::lowest()) : T(0);
  grid.zero_value = std::is_same_v<T, float> ? float(volume.texture_value_scale_offset().y) : 0.0f;
  const ValueMap map = volume.value_map();  // what the shader computes from a raw voxel, in double
  for (std::size_t i = 0; i < r.lo.size(); ++i) {
    grid.lo[i] = map(double(r.lo[i]));
    grid.hi[i] = map(double(r.hi[i]));
    grid.zero[i] = r.lo[i] == zero_raw && r.hi[i] == zero_raw;
  }
  return grid;
}

}  // namespace

int macro_cells(int voxels) { return std::max((voxels + kMacroCellSize - 1) / kMacroCellSize, 1); }

glm::ivec3 macro_cells(glm::ivec3 size) { return {macro_cells(size.x), macro_cells(size.y), macro_cells(size.z)}; }

MacroCellGrid macro_cell_ranges(const Volume& volume, const BrickRegion& region) {
  switch (volume.type) {
    case VoxelType::uint8: return ranges_typed<uint8_t>(volume, region);
    case VoxelType::uint16: return ranges_typed<uint16_t>(volume, region);
    case VoxelType::int16: return ranges_typed<int16_t>(volume, region);
    case VoxelType::float32: return ranges_typed<float>(volume, region);
  }
  return {};
}

std::vector<std::uint8_t> classify_macro_cells(const MacroCellGrid& grid, const Transparency& transparency) {
  bool zero_point = transparency.point_value_transparent(grid.zero_value);
  bool zero_segment = transparency.segment_value_transparent(grid.zero_value);
  std::vector<std::uint8_t> occupancy(grid.lo.size());
  for (std::size_t c = 0; c < occupancy.size(); ++c) {
    bool finite = std::isfinite(grid.lo[c]) && std::isfinite(grid.hi[c]);
    bool empty_point = grid.zero[c] ? zero_point : finite && transparency.points_transparent(grid.lo[c], grid.hi[c]);
    bool empty_segment = grid.zero[c] ? zero_segment : finite && transparency.segments_transparent(grid.lo[c], grid.hi[c]);
    occupancy[c] = empty_point && empty_segment ? 0 : empty_point ? kEmptyForPointSamples : 255;
  }
  return occupancy;
}

}  // namespace strata
