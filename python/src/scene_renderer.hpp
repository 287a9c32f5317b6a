#pragma once
// strata.Renderer: a scene's devices, pipelines and uploaded bricks, kept between calls so that a new
// camera, size, setting or transfer function renders without uploading the bricks again
// (Renderer::set_transfer_function). Owns the engine's Renderer and the volume sequence it borrows;
// holds a reference to the NumPy array it borrows voxels from.
//
// Threads: Python's; the GIL is released while the engine works, so calls on one object from two
// Python threads are serialized by a mutex. Throws the engine's InputError and VulkanError.
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nanobind/nanobind.h>

#include "scenes.hpp"

namespace strata::python {

struct RendererLayout {
  int devices = 1;
  int bricks_per_device = 1;
};

class SceneRenderer {
 public:
  SceneRenderer(SceneRequest request, RendererLayout layout);
  ~SceneRenderer();
  // The scene again, changed (the Python side merges the caller's sections into the JSON): its
  // volume and spacing must be the ones this renderer was made with. Returns {"eyes": [arrays],
  // "stats": {...}, "background": (r, g, b, a)}.
  nb::dict render(const std::string& json, const SceneOverrides& overrides, const std::optional<std::string>& stereo);

 private:
  SceneRequest base_;
  RendererLayout layout_;
  Scene scene_;
  DeclaredVolume declared_;  // its header, read once: every render checks the view against it
  std::unique_ptr<VolumeSequence> sequence_;
  std::unique_ptr<Renderer> renderer_;  // borrows sequence_: declared after it
  double startup_ms_ = 0.0;
  bool first_frame_ = true;
  std::mutex mutex_;
};

}  // namespace strata::python
