#include "strata/io/declared_volume.hpp"

#include "strata/io/volume_file.hpp"
#include "strata/io/volume_sequence.hpp"
#include "strata/io/scene_file.hpp"

namespace strata {

Volume DeclaredVolume::description() const { return Volume{dims, spacing, type, {0.0, 1.0}, {}}; }

DeclaredVolume declared_volume(const Scene& scene) {
  const VolumeSource& source = scene.volume;
  DeclaredVolume declared;
  declared.steps = count_time_steps(scene);
  if (source.given) {
    declared.dims = source.given->dims;
    declared.type = source.given->type;
    declared.spacing = source.given->spacing;
    declared.name = "volume";
    return declared;
  }
  if (source.generator) {
    declared.dims = source.dims;
    declared.type = source.type;
    declared.spacing = scene.spacing;
    declared.name = "volume.dims";
    declared.generated = true;
    return declared;
  }
  VolumeFileInfo info = volume_file_info(single_file_source(source));
  Volume volume = declared.description();
  volume.spacing = info.spacing;
  apply_scene_spacing(volume, info, scene.spacing, scene.spacing_from_scene);  // the one rule of which wins
  declared.dims = info.dims;
  declared.type = info.type;
  declared.spacing = volume.spacing;
  declared.name = info.file.string();
  declared.spacing_from_file = info.has_spacing && !scene.spacing_from_scene;
  return declared;
}

}  // namespace strata
