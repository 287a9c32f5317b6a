#pragma once
// Whether a volume, as its header declares it, can be held by the devices a render asks for: judged
// before any voxel is read or generated, so that a 16 GiB volume that no brick layout could hold is
// refused in milliseconds, not after a minute of filling memory.
//
// Thread-safe. Errors are InputError (scene.hpp).
#include "strata/io/declared_volume.hpp"
#include "strata/render/multi_device_renderer.hpp"
#include "strata/io/scene_checks.hpp"
#include "strata/vk/instance.hpp"

namespace strata {

// Throws InputError when, however the kd-tree cuts the volume into its ranks * devices *
// bricks_per_device bricks (one per device with --partition time), some brick would be larger than a
// device's 3D image limit (maxImageDimension3D) along an axis; or when the voxels a device must hold
// at the least (its share of each step, ghosts aside) do not fit its memory budget by the residency
// rule (plan_residency). These are necessary conditions: the renderer still checks the bricks it makes.
void check_volume_fits_devices(const vk::Instance& instance, const DeclaredVolume& volume,
                               const MultiDeviceOptions& options, const SettingNames& names);

}  // namespace strata
