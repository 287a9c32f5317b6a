#pragma once
// The views a render draws: the mono camera, or the two eyes of a stereo pair. Shared by the
// single-process and the cluster paths, which must order each eye's bricks the same way.
#include <string>
#include <vector>

#include <strata/core/camera.hpp>
#include <strata/core/scene.hpp>

namespace strata::app {

// One eye (or the mono camera): its rays, and the camera whose eye is where those rays start, for
// the visibility order and the partial files' metadata.
struct EyeView {
  CameraRays rays;
  Camera camera;
  std::string suffix;  // of partial file names: "", "_left" or "_right"
};

// One view for mono, left and right for stereo (stereo.hpp's off-axis pair).
std::vector<EyeView> eye_views(const Scene& scene);

}  // namespace strata::app
