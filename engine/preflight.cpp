#include "preflight.hpp"

#include "device_fit.hpp"
#include "host_memory.hpp"
#include "volume_files/voxel_stream.hpp"

namespace strata {

DeclaredVolume preflight_scene(const Scene& scene, const SettingNames& names, const vk::Instance* instance,
                               const MultiDeviceOptions& devices) {
  DeclaredVolume declared = declared_volume(scene);
  check_scene_numbers(scene, declared, names);
  if (instance) check_volume_fits_devices(*instance, declared, devices, names);
  if (declared.generated)
    require_host_memory(declared.step_bytes(), names("volume.dims"),
                        dims_text(declared.dims) + " voxels of " + to_string(declared.type));
  return declared;
}

}  // namespace strata
