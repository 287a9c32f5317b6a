#include "eye_views.hpp"

namespace strata::app {

std::vector<EyeView> eye_views(const Scene& scene) {
  if (scene.stereo.mode == StereoMode::mono)
    return {{camera_rays(scene.camera, scene.width, scene.height), scene.camera, ""}};
  StereoPair pair = stereo_pair(scene.camera, scene.width, scene.height, scene.stereo);
  auto moved = [&](glm::dvec3 eye) {
    Camera c = scene.camera;
    c.target += eye - c.eye;  // the view axes stay parallel
    c.eye = eye;
    return c;
  };
  return {{pair.left, moved(pair.left_eye), "_left"}, {pair.right, moved(pair.right_eye), "_right"}};
}

}  // namespace strata::app
