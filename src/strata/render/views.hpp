#pragma once
// What a frame shows (View) and the eyes it is rendered from (EyeView): the mono camera, or the two
// eyes of an off-axis stereo pair (core/stereo.hpp). Every path that renders (the command, the viewer,
// the cluster, an embedding application) takes its eyes from here, so that each eye's bricks are put
// in the same visibility order everywhere.
#include <string>
#include <vector>

#include "strata/core/camera.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/stereo.hpp"

namespace strata {

struct View {
  Camera camera;
  StereoSettings stereo;  // mode mono: one eye; any other mode: a left and a right eye
  int width = 512, height = 512;  // of each eye's image
  RenderSettings settings;
  int step = 0;  // the time step shown, 0 <= step < the volume's steps
};

// The scene's own view: its camera, stereo settings, image size and render settings; step 0.
View view_of(const Scene& scene);

// One eye: its rays, and the camera whose eye is where those rays start (parallel view axes), for the
// visibility order and the partial files' metadata.
struct EyeView {
  CameraRays rays;
  Camera camera;
  std::string suffix;  // of per-eye file names: "", "_left" or "_right"
};

// One eye for mono, left then right for stereo.
std::vector<EyeView> eye_views(const View& view);

}  // namespace strata
