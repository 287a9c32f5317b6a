#include "strata/partition/value_ranges.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace strata {
namespace {

// Stored values of one type: min and max run on them, and only the boxes' extremes are mapped. The
// storage is not zeroed first (every entry is written once): that would cost as much as a pass.
template <class T>
struct Extremes {
  explicit Extremes(std::size_t count) : lo(new T[count]), hi(new T[count]), size(count) {}
  std::unique_ptr<T[]> lo, hi;
  std::size_t size;
};

std::size_t span_size(VoxelSpan s) { return std::size_t(s.last - s.first + 1); }

// The voxels any span along an axis covers, [least first, greatest last].
VoxelSpan cover(const std::vector<VoxelSpan>& spans) {
  VoxelSpan all = spans.front();
  for (VoxelSpan s : spans) all = {std::min(all.first, s.first), std::max(all.last, s.last)};
  return all;
}

void check_spans(const Volume& volume, const std::array<std::vector<VoxelSpan>, 3>& spans) {
  const glm::ivec3 held = volume.held_dims();
  if (volume.voxels().size() != volume_bytes(held, volume.type))
    throw std::invalid_argument("value_ranges: the volume's voxels do not fill the box it holds");
  for (int a = 0; a < 3; ++a) {
    if (spans[a].empty()) throw std::invalid_argument("value_ranges: an axis without spans");
    for (VoxelSpan s : spans[a])
      if (s.first > s.last || s.first < volume.data_lo[a] || s.last >= volume.data_lo[a] + held[a])
        throw std::invalid_argument("value_ranges: a span outside the voxels the volume holds");
  }
}

// The x pass, over every row the y and z spans cover: (x spans) x (rows along y) x (rows along z),
// x fastest. A float that is not finite makes its spans' range -inf to +inf, so that no test calls
// them empty.
template <class T>
Extremes<T> reduce_rows(const Volume& volume, const std::vector<VoxelSpan>& xs, VoxelSpan ys, VoxelSpan zs) {
  Extremes<T> out(xs.size() * span_size(ys) * span_size(zs));
  const int x0 = volume.data_lo.x;  // the first voxel a row holds
  std::size_t o = 0;
  for (int z = zs.first; z <= zs.last; ++z)
    for (int y = ys.first; y <= ys.last; ++y) {
      const std::size_t start = volume.index(std::size_t(x0), std::size_t(y), std::size_t(z));
      const std::byte* row = volume.voxels().data() + start * sizeof(T);
      for (VoxelSpan s : xs) {
        // Branch-free, from the type's extremes: three independent chains in one loop, which the
        // compiler vectorizes for integers. A NaN drops out of both (std::min and std::max keep
        // their first argument when the comparison is false), and `finite` catches it.
        T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
        bool finite = true;
        for (int x = s.first - x0; x <= s.last - x0; ++x) {
          T v;
          std::memcpy(&v, row + std::size_t(x) * sizeof(T), sizeof(T));  // not a cast: no alignment for T
          if constexpr (std::is_floating_point_v<T>) finite &= std::abs(v) <= std::numeric_limits<T>::max();
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        if constexpr (std::is_floating_point_v<T>) {
          if (!finite) lo = -std::numeric_limits<T>::infinity(), hi = std::numeric_limits<T>::infinity();
        }
        out.lo[o] = lo;
        out.hi[o] = hi;
        ++o;
      }
    }
  return out;
}

// One later pass: reduces axis `axis` (1 or 2) of a grid of `in_dims` (x fastest), whose entries
// along that axis are the voxels from `origin` on, to one entry per span. Entries that differ only
// along the axes below `axis` lie in contiguous lines, which are combined whole.
template <class T>
Extremes<T> reduce_axis(const Extremes<T>& in, glm::ivec3 in_dims, int axis, const std::vector<VoxelSpan>& spans,
                        int origin) {
  const std::size_t line = axis == 1 ? std::size_t(in_dims.x) : std::size_t(in_dims.x) * std::size_t(in_dims.y);
  const std::size_t lines_in = std::size_t(in_dims[axis]), outer = axis == 1 ? std::size_t(in_dims.z) : 1;
  Extremes<T> out(outer * spans.size() * line);
  for (std::size_t o = 0; o < outer; ++o)
    for (std::size_t s = 0; s < spans.size(); ++s) {
      T* lo = out.lo.get() + (o * spans.size() + s) * line;
      T* hi = out.hi.get() + (o * spans.size() + s) * line;
      for (int v = spans[s].first; v <= spans[s].last; ++v) {
        const std::size_t at = (o * lines_in + std::size_t(v - origin)) * line;
        const T* from_lo = in.lo.get() + at;
        const T* from_hi = in.hi.get() + at;
        if (v == spans[s].first) {
          std::copy(from_lo, from_lo + line, lo);
          std::copy(from_hi, from_hi + line, hi);
          continue;
        }
        for (std::size_t i = 0; i < line; ++i) {
          lo[i] = std::min(lo[i], from_lo[i]);
          hi[i] = std::max(hi[i], from_hi[i]);
        }
      }
    }
  return out;
}

// x, then y, then z, each pass keeping the first of equal values (std::min and std::max return their
// first argument on a tie): of equal extremes the first in memory order wins, as in the scans this one
// replaced, so that -0 and +0 (equal, but mapped to -0 and +0 by a range from 0) come out as before.
template <class T>
BoxValueRanges ranges_typed(const Volume& volume, const std::array<std::vector<VoxelSpan>, 3>& spans) {
  const VoxelSpan ys = cover(spans[1]), zs = cover(spans[2]);
  glm::ivec3 dims(int(spans[0].size()), int(span_size(ys)), int(span_size(zs)));
  Extremes<T> r = reduce_rows<T>(volume, spans[0], ys, zs);
  r = reduce_axis(r, dims, 1, spans[1], ys.first);
  dims.y = int(spans[1].size());
  r = reduce_axis(r, dims, 2, spans[2], zs.first);
  dims.z = int(spans[2].size());
  BoxValueRanges out{dims, std::vector<double>(r.size), std::vector<double>(r.size), std::vector<std::uint8_t>(r.size)};
  const T zero_raw = std::is_same_v<T, std::int16_t> ? T(std::numeric_limits<std::int16_t>::lowest()) : T(0);
  const ValueMap map = volume.value_map();
  for (std::size_t i = 0; i < r.size; ++i) {
    out.lo[i] = map(double(r.lo[i]));
    out.hi[i] = map(double(r.hi[i]));
    out.zero[i] = r.lo[i] == zero_raw && r.hi[i] == zero_raw;
  }
  return out;
}

}  // namespace

BoxValueRanges value_ranges(const Volume& volume, const std::array<std::vector<VoxelSpan>, 3>& spans) {
  check_spans(volume, spans);
  switch (volume.type) {
    case VoxelType::uint8: return ranges_typed<std::uint8_t>(volume, spans);
    case VoxelType::int8: return ranges_typed<std::int8_t>(volume, spans);
    case VoxelType::uint16: return ranges_typed<std::uint16_t>(volume, spans);
    case VoxelType::int16: return ranges_typed<std::int16_t>(volume, spans);
    case VoxelType::float32: return ranges_typed<float>(volume, spans);
  }
  throw std::invalid_argument("value_ranges: unknown VoxelType");
}

glm::dvec2 value_range_over(const Volume& volume, glm::ivec3 lo, glm::ivec3 hi) {
  const BoxValueRanges r = value_ranges(volume, {{{{lo.x, hi.x - 1}}, {{lo.y, hi.y - 1}}, {{lo.z, hi.z - 1}}}});
  return {r.lo[0], r.hi[0]};
}

}  // namespace strata
