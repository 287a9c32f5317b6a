#include "preflight.hpp"

#include "device_fit.hpp"
#include "host_memory.hpp"
#include "ray_cast_setup.hpp"
#include "volume_files/voxel_stream.hpp"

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
