#include "strata/render/preflight.hpp"

#include "strata/render/device_fit.hpp"
#include "strata/core/host_memory.hpp"
#include "strata/core/ray_cast_setup.hpp"
#include "strata/io/voxel_stream.hpp"

namespace strata {

DeclaredVolume preflight_scene(const Scene& scene, const SettingNames& names, const vk::Instance* instance,
                               const MultiDeviceOptions& devices) {
  DeclaredVolume declared = declared_volume(scene);
  check_scene_numbers(scene, declared, names);
  if (instance) {
    MultiDeviceOptions layout = devices;
    layout.reach = sample_reach(scene.render, declared.spacing);  // the ghost layers the renderer will keep
    check_volume_fits_devices(*instance, declared, layout, names);
  }
  if (declared.generated)
    require_host_memory(declared.step_bytes(), names("volume.dims"),
                        dims_text(declared.dims) + " voxels of " + to_string(declared.type));
  return declared;
}

}  // namespace strata
