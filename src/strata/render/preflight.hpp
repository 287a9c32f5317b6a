#pragma once
// Everything about a prepared scene (file read, flags applied) that can be known before its voxels are
// read or generated, checked in one call by each command that renders (render, view, the cluster):
// the numbers of the view (scene_checks.hpp), a generated volume against host memory (files are
// checked by their readers, which know how much of a file a rank reads), and with devices, the volume
// against their image limits and memory budget (device_fit.hpp). Reads headers, no voxels.
//
// Thread-safe. Errors are InputError (scene.hpp), naming the setting or file at fault.
#include "strata/io/declared_volume.hpp"
#include "strata/render/multi_device_renderer.hpp"
#include "strata/io/scene_checks.hpp"
#include "strata/vk/instance.hpp"

namespace strata {

// `instance`: null when nothing renders on a device (the CPU reference); `devices`: the layout the
// renderer will be given.
DeclaredVolume preflight_scene(const Scene& scene, const SettingNames& names, const vk::Instance* instance,
                               const MultiDeviceOptions& devices);

}  // namespace strata
