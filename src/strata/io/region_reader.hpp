#pragma once
// Reading one box of voxels out of an uncompressed volume file by offset, for a cluster rank that
// renders only part of the volume (docs/cluster.md). What comes out is what read_volume_file would
// hold for those voxels: native byte order, flipped axes put back, float64 as float32, fill voxels
// made empty.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "strata/io/volume_file.hpp"

namespace strata {

// Whether `info`'s voxels can be read a box at a time: raw encoding (raw files with or without a
// sidecar, NRRD and MetaImage raw, uncompressed NIfTI). A gzip or zlib stream has to be inflated from
// its start, and the NetCDF library owns the layout of its files, so those are read whole.
bool readable_by_offset(const VolumeFileInfo& info);

// The voxels of box [lo, hi) of the volume (voxel indices after flipping) in the stored type and
// native byte order, x fastest. Adds the bytes taken from the file to *bytes_read. Throws InputError
// as read_step_bytes does for a file whose size disagrees with its header.
std::vector<std::byte> read_box_bytes(const VolumeFileInfo& info, glm::ivec3 lo, glm::ivec3 hi,
                                      std::uint64_t& bytes_read);

// A Volume of info's dims that holds box [lo, hi) only (Volume::data_lo, data_dims). `value_range` is
// in stored units, as decode_voxels takes it. Float data maps it to [0, 1], and it must be the whole
// file's (coarse_cost_grid.hpp finds it): a box's own min and max would map each rank's voxels
// differently.
Volume read_volume_box(const VolumeFileInfo& info, glm::ivec3 lo, glm::ivec3 hi, std::optional<glm::dvec2> value_range,
                       std::uint64_t& bytes_read);

}  // namespace strata
