#include "strata/io/patient_camera.hpp"

#include <cmath>

#include "strata/core/errors.hpp"

namespace strata {

namespace {

// Direction cosines as files write them: decimal strings of a few digits.
constexpr double kRotationTolerance = 1e-4;

glm::dvec3 to_lps(glm::dvec3 p, CameraSpace space) { return space == CameraSpace::ras ? glm::dvec3(-p.x, -p.y, p.z) : p; }

void check_rotation(const glm::dmat3& d, const std::string& where) {
  const glm::dmat3 should_be_identity = glm::transpose(d) * d;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(should_be_identity[c][r] - (r == c ? 1.0 : 0.0)) > kRotationTolerance)
        throw InputError(where + ": camera.space: the volume's axes are not orthogonal in patient space (a sheared "
                                 "pose); Strata renders in the volume's own frame and does not resample");
  if (glm::determinant(d) < 0.0)  // make_right_handed turns a mirrored file's pose into a rotation first
    throw InputError(where + ": camera.space: the volume's axes are left-handed in patient space (a mirrored "
                             "pose); no camera undoes a mirror: read the file with make_right_handed");
}

}  // namespace

Camera camera_in_volume_frame(const Camera& camera, CameraSpace space, const VolumeFileInfo& info,
                              const std::string& where) {
  if (space == CameraSpace::volume) return camera;
  if (!info.patient)
    throw InputError(where + ": camera.space: " + info.file.string() + " states no pose in patient space (" +
                     to_string(info.format) + "); give the camera in the volume's frame");
  const glm::dmat3& d = info.patient->directions;
  check_rotation(d, where);
  // Voxel i's centre is at box_lo + (i + 1/2) spacing in the volume's frame and at origin + D (spacing
  // i) in the patient's, so w = D^T (p - origin) + box_lo + spacing / 2.
  const glm::dvec3 box_lo = -0.5 * glm::dvec3(info.dims) * info.spacing;
  const glm::dmat3 to_volume = glm::transpose(d);
  auto point = [&](glm::dvec3 p) { return to_volume * (to_lps(p, space) - info.patient->origin) + box_lo + 0.5 * info.spacing; };
  Camera out = camera;
  out.eye = point(camera.eye);
  out.target = point(camera.target);
  out.up = to_volume * to_lps(camera.up, space);
  return out;
}

}  // namespace strata
