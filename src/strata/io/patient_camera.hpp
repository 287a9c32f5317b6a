#pragma once
// A scene's camera given in patient coordinates (`camera.space`: "LPS", DICOM's, or "RAS", NIfTI's;
// millimetres), taken into the volume's own frame, where Strata renders: the box centred at the
// origin, x, y, z along the voxel axes. The file's pose (VolumeFileInfo::patient) is a rotation and
// a translation, so the camera moves rigidly and the picture is the volume in its true pose: an
// oblique acquisition is seen as the patient lay. Bricking, skipping, the time partition and MPI
// reading are untouched; they all work in the volume's frame.
#include <string>

#include "strata/core/camera.hpp"
#include "strata/io/volume_file.hpp"

namespace strata {

enum class CameraSpace { volume, lps, ras };

// `camera` (eye, target and up in `space`) in the volume's frame for a volume described by `info`
// with `spacing` (the header's). Throws InputError starting "WHERE: camera.space: " when the file
// states no pose, or a pose that is not a rotation: a sheared one (Strata does not resample), or a
// left-handed one, which no camera can undo (make_right_handed, volume_file.hpp, reads such a
// file with x reversed first; a scene with camera.space does).
Camera camera_in_volume_frame(const Camera& camera, CameraSpace space, const VolumeFileInfo& info,
                              const std::string& where);

}  // namespace strata
