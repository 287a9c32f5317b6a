#pragma once
// A scene's volume as its headers declare it (or the scene, for a generator), read before any voxel:
// what the checks made before loading (preflight.hpp) judge, so that a volume too large for the devices
// or the host is refused before gigabytes are read or generated.
//
// Thread-safe. Errors are the readers' InputError (scene.hpp).
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "strata/core/scene.hpp"
#include "strata/core/volume.hpp"

namespace strata {

struct DeclaredVolume {
  glm::ivec3 dims{0};
  VoxelType type = VoxelType::uint8;  // in memory
  glm::dvec3 spacing{1.0};            // as the render uses it: the scene's over the header's
  int steps = 1;                      // time steps VolumeSequence(scene) will have
  std::string name;                   // the file ("ct.nrrd"), or "volume.dims" for a generator
  bool spacing_from_file = false;     // the file's header gives the spacing in use (not the scene)
  bool generated = false;

  std::uint64_t step_bytes() const { return volume_bytes(dims, type); }
  // The volume as Volume describes one, without voxels (the box, extent).
  Volume description() const;
};

// Reads headers only: the file of the scene's time step (of a "files" pattern, that step's file).
DeclaredVolume declared_volume(const Scene& scene);

}  // namespace strata
