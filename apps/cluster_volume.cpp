#include "cluster_volume.hpp"

#include "all_gather.hpp"
#include "coarse_cost_grid.hpp"
#include "ray_cast_setup.hpp"
#include "volume_files/region_reader.hpp"
#include "volume_files/volume_file.hpp"

namespace strata::app {
namespace {

// Runs `work` on this rank and tells every rank whether any rank failed; the first failure (by rank)
// is rethrown everywhere as the same InputError. Returns every rank's payload.
template <class Work>
std::vector<std::vector<std::byte>> agreed(Communicator& communicator, Work&& work) {
  GatheredShare share;
  try {
    share.payload = work();
  } catch (const InputError& e) {
    share.error = e.what();
  }
  std::vector<std::vector<std::byte>> all = all_gather(communicator, encode_share(share));
  std::vector<std::vector<std::byte>> payloads;
  for (const std::vector<std::byte>& message : all) {
    GatheredShare decoded = decode_share(message);
    if (!decoded.error.empty()) throw InputError(decoded.error);
    payloads.push_back(std::move(decoded.payload));
  }
  return payloads;
}

// The bricks this rank renders form one kd subtree, so their boxes plus ghosts fit one box; only
// bricks that can show anything are uploaded, so only theirs are read.
std::pair<glm::ivec3, glm::ivec3> rank_box(const BrickPartition& partition, const Volume& shape,
                                           const MultiDeviceOptions& options) {
  auto [first, last] = rank_bricks(options, options.rank);
  glm::ivec3 lo(INT32_MAX), hi(INT32_MIN);
  for (int id = first; id < last; ++id) {
    if (partition.bricks()[std::size_t(id)].empty) continue;
    auto [blo, bhi] = partition.with_ghosts(id, shape, kGhostLayers);  // the ghost layers brick_region gives a device
    lo = glm::min(lo, blo), hi = glm::max(hi, bhi);
  }
  if (lo.x > hi.x) {  // nothing to render: a Volume holds at least one voxel
    lo = partition.bricks()[std::size_t(first)].lo;
    hi = lo + 1;
  }
  return {lo, hi};
}

ClusterVolume read_by_offset(const Scene& scene, const VolumeFileInfo& info, const MultiDeviceOptions& options,
                             Communicator& communicator) {
  ClusterVolume out;
  out.volume_bytes = info.step_bytes();
  const int cell_size = kCoarseCellSize;
  auto [first_row, last_row] = coarse_rows_of(options.rank, options.ranks, coarse_cells(info.dims.z, cell_size));
  std::vector<CoarseRows> shares;
  for (const std::vector<std::byte>& payload : agreed(communicator, [&] {
         return encode_coarse_rows(scan_coarse_rows(info, cell_size, first_row, last_row, out.bytes_read));
       }))
    shares.push_back(decode_coarse_rows(payload));
  const FileCoarseGrid coarse = assemble_coarse_grid(info, scene.volume.range, cell_size, shares);

  Volume shape;  // the whole volume's dims and spacing, no voxels
  shape.dims = info.dims;
  shape.spacing = info.spacing;
  apply_scene_spacing(shape, info, scene.spacing, scene.spacing_from_scene);
  out.partition = BrickPartition::build(coarse.grid, shape.spacing, scene.transfer_function,
                                        options.ranks * options.devices * options.bricks_per_device,
                                        options.devices * options.bricks_per_device);
  auto [lo, hi] = rank_box(*out.partition, shape, options);
  agreed(communicator, [&] {
    out.volume = read_volume_box(info, lo, hi, coarse.value_range, out.bytes_read);
    return std::vector<std::byte>{};
  });
  out.volume.spacing = shape.spacing;
  out.warnings = info.warnings;
  out.warnings.insert(out.warnings.end(), shape.warnings.begin(), shape.warnings.end());
  return out;
}

}  // namespace

ClusterVolume load_cluster_volume(const Scene& scene, const MultiDeviceOptions& options, Communicator& communicator) {
  if (scene.volume.generator) {
    ClusterVolume out;
    out.volume = make_volume(scene);
    out.volume_bytes = out.volume.data.size();
    return out;
  }
  const VolumeFileInfo info = volume_file_info(scene.volume);
  if (readable_by_offset(info)) return read_by_offset(scene, info, options, communicator);
  ClusterVolume out;
  out.volume = make_volume(scene);
  out.volume_bytes = out.bytes_read = info.step_bytes();
  out.warnings = out.volume.warnings;
  out.warnings.push_back(info.file.string() + ": " + to_string(info.data.encoding) +
                         " data cannot be read by offset, so every rank reads the whole file");
  return out;
}

}  // namespace strata::app
