#include "strata/render/views.hpp"

namespace strata {

View view_of(const Scene& scene) { return {scene.camera, scene.stereo, scene.width, scene.height, scene.render, 0}; }

std::vector<EyeView> eye_views(const View& view) {
  if (view.stereo.mode == StereoMode::mono) return {{camera_rays(view.camera, view.width, view.height), view.camera, ""}};
  StereoPair pair = stereo_pair(view.camera, view.width, view.height, view.stereo);
  auto moved = [&](glm::dvec3 eye) {
    Camera c = view.camera;
    c.target += eye - c.eye;  // the view axes stay parallel
    c.eye = eye;
    return c;
  };
  return {{pair.left, moved(pair.left_eye), "_left"}, {pair.right, moved(pair.right_eye), "_right"}};
}

}  // namespace strata
