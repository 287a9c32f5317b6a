#include "cluster_volume.hpp"

#include <strata/composite/all_gather.hpp>
#include "cluster_settings.hpp"
#include <strata/partition/coarse_cost_grid.hpp>
#include <strata/io/coarse_rows_scan.hpp>
#include <strata/core/ray_cast_setup.hpp>
#include <strata/io/region_reader.hpp>
#include <strata/io/volume_file.hpp>
#include <strata/io/scene_file.hpp>

namespace strata::app {
namespace {

// The bricks this rank renders form one kd subtree, so their boxes plus ghosts fit one box; only
// bricks that can show anything are uploaded, so only theirs are read.
// The partition judges emptiness for the trilinear cell past a face; settings that read further
// (sample_reach) read every brick, and the renderer judges them again.
std::pair<glm::ivec3, glm::ivec3> rank_box(const BrickPartition& partition, const Volume& shape,
                                           const MultiDeviceOptions& options, SampleReach reach) {
  auto [first, last] = rank_bricks(options, options.rank);
  glm::ivec3 lo(INT32_MAX), hi(INT32_MIN);
  for (int id = first; id < last; ++id) {
    if (reach.values <= 1 && partition.bricks()[std::size_t(id)].empty) continue;
    auto [blo, bhi] = partition.with_ghosts(id, shape, reach.ghosts);  // the ghost layers brick_region gives a device
    lo = glm::min(lo, blo), hi = glm::max(hi, bhi);
  }
  if (lo.x > hi.x) {  // nothing to render: a Volume holds at least one voxel
    lo = partition.bricks()[std::size_t(first)].lo;
    hi = lo + 1;
  }
  return {lo, hi};
}

// The whole volume's dims, voxel type and spacing, no voxels.
Volume volume_shape(const Scene& scene, const VolumeFileInfo& info) {
  Volume shape;
  shape.dims = info.dims;
  shape.type = info.type;
  shape.spacing = info.spacing;
  apply_scene_spacing(shape, info, scene.spacing, scene.spacing_from_scene);
  return shape;
}

// The coarse pass (a slab each, then every rank's rows to every rank), the partition, and this rank's
// box. Each step's failure on any rank stops all of them.
ClusterVolume read_by_offset(const Scene& scene, const VolumeFileInfo& info, const MultiDeviceOptions& options,
                             RankAgreement& agreement) {
  ClusterVolume out;
  out.volume_bytes = info.step_bytes();
  const int cell_size = kCoarseCellSize;
  std::vector<std::byte> mine = agreement.step([&] {
    check_brick_count(info.dims, options.ranks, options.devices, options.bricks_per_device);
    auto [first_row, last_row] = coarse_rows_of(options.rank, options.ranks, coarse_cells(info.dims.z, cell_size));
    return encode_coarse_rows(scan_coarse_rows(info, cell_size, first_row, last_row, out.bytes_read));
  });
  const std::vector<std::vector<std::byte>> all = all_gather(agreement.communicator(), std::move(mine));
  agreement.step([&] {
    std::vector<CoarseRows> shares;
    for (const std::vector<std::byte>& payload : all) shares.push_back(decode_coarse_rows(payload));
    const FileCoarseGrid coarse = assemble_coarse_grid(info, scene.volume.range, cell_size, shares);
    const Volume shape = volume_shape(scene, info);
    out.partition = BrickPartition::build(coarse.grid, shape.spacing, scene.transfer_function,
                                          options.ranks * options.devices * options.bricks_per_device,
                                          options.devices * options.bricks_per_device);
    out.reach = sample_reach(scene.render, shape.spacing);
    auto [lo, hi] = rank_box(*out.partition, shape, options, out.reach);
    out.volume = read_volume_box(info, lo, hi, coarse.value_range, out.bytes_read);
    out.volume.spacing = shape.spacing;
    out.warnings = info.warnings;
    out.warnings.insert(out.warnings.end(), shape.warnings.begin(), shape.warnings.end());
  });
  return out;
}

// A volume made whole on this rank: generated, or a file that cannot be read by offset.
ClusterVolume whole_volume(const Scene& scene, const std::optional<VolumeFileInfo>& info) {
  ClusterVolume out;
  out.volume = make_volume(scene);
  out.volume_bytes = out.volume.voxels().size();
  out.reach = sample_reach(scene.render, out.volume.spacing);
  if (!info) return out;
  out.volume_bytes = out.bytes_read = info->step_bytes();
  out.warnings = out.volume.warnings;
  out.warnings.push_back(info->file.string() + ": " + to_string(info->data.encoding) +
                         " data cannot be read by offset, so every rank reads the whole file");
  return out;
}

}  // namespace

ClusterVolume load_cluster_volume(const Scene& scene, const MultiDeviceOptions& options, RankAgreement& agreement) {
  // The header, or the whole volume where it is not read by offset; then every rank checks that it
  // reads the same shape the same way, since the coarse pass's messages follow from both.
  struct Start {
    std::optional<VolumeFileInfo> info;
    std::optional<ClusterVolume> whole;
    Settings settings;
  };
  Start start = agreement.step([&] {
    Start s;
    if (!scene.volume.generator) s.info = volume_file_info(single_file_source(scene.volume));
    const bool by_offset = s.info && readable_by_offset(*s.info);
    s.settings.add("volume read by offset", by_offset);
    if (s.info) {
      s.settings.add("volume file format", to_string(s.info->format));
      s.settings.add("volume file encoding", to_string(s.info->data.encoding));
      s.settings.add("volume file voxel type", to_string(s.info->stored_type));
    }
    if (by_offset) {
      add_volume_settings(s.settings, volume_shape(scene, *s.info));
    } else {
      s.whole = whole_volume(scene, s.info);
      add_volume_settings(s.settings, s.whole->volume);
    }
    return s;
  });
  agree_on_settings(agreement, start.settings);
  if (start.whole) return std::move(*start.whole);
  return read_by_offset(scene, *start.info, options, agreement);
}

}  // namespace strata::app
