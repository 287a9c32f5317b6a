#pragma once
// A scene: the volume (or how to make it), the transfer function, the camera, the image and the
// render settings. Parsed from JSON (docs/scene.md); every field has the default listed there.
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>

#include "strata/core/camera.hpp"
#include "strata/core/clipping.hpp"
#include "strata/core/errors.hpp"
#include "strata/core/stereo.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/volume.hpp"

namespace strata {


enum class Generator { marschner_lobb, constant, sphere, blobs };

struct VolumeSource {
  // Exactly one of generator, file, files or given is set.
  std::optional<Generator> generator;
  std::filesystem::path file;  // absolute, resolved against the scene file's folder
  // A time-varying volume, one file per step: a printf-style pattern with one integer conversion
  // ("steps/t%03d.raw"), absolute, and the inclusive range of step numbers it is formatted with.
  std::filesystem::path files;
  glm::ivec2 file_steps{0, 0};
  int steps = 1;                            // blobs: the time steps of one period
  glm::ivec3 dims{0};
  VoxelType type = VoxelType::uint8;        // of the file, or the generator's output (default uint8)
  // The values that map to 0 and 1, in the file's rescaled units (HU for CT: io/volume_file.hpp,
  // Rescale); for integer data a window, without which the type's full range maps.
  std::optional<glm::dvec2> range;
  // The camera is in patient coordinates (camera.space): a file whose pose is mirrored (left-handed,
  // as radiological NIfTI files and dcm2niix store it) is read with x reversed, which makes its pose
  // a rotation that a camera can follow (volume_file_info).
  bool right_handed = false;
  double value = 0.5;                       // constant
  double value_inside = 1.0;                // sphere
  double value_outside = 0.0;               // sphere
  double radius = 0.0;                      // sphere, world units; 0 means 0.4 of the smallest extent
  // A file whose header gives dims and type leaves dims at 0 (docs/formats.md).
  std::string variable;                     // NetCDF: the variable to render; empty: the only gridded one
  int time_step = 0;                        // the time step of a time-varying file or series of files
  bool time_step_given = false;             // "time_step" was in the scene: render that step alone
  // The application's voxels (a Python array; parse_scene with a VoxelArray, io/scene_file.hpp): a
  // volume that borrows them, checked when the scene was parsed. One static step, as a raw file is.
  std::shared_ptr<const Volume> given;
};

// Blinn-Phong coefficients of gradient shading (shaders/shading.h); the light is a headlight.
struct Lighting {
  double ambient = 0.3;
  double diffuse = 0.7;
  double specular = 0.3;  // white, added to the shaded emission
  double shininess = 24.0;
};

// How the voxels are interpolated: trilinear, or the tricubic B-spline (8 linear fetches, smoother
// and not interpolating: see docs/optics.md).
enum class Filter { linear, cubic };

struct RenderSettings {
  double step = 0.5;                 // world units between lattice samples
  double ert_transmittance = 1e-3;   // stop a ray once its transmittance falls below this; 0 disables
  glm::dvec4 background{0.0};        // straight (not premultiplied) RGBA, used when writing PNG
  bool skipping = true;              // empty-space skipping: lossless (bit-identical images), so on by default
  bool shading = false;              // gradient shading; on when the scene has "lighting"
  bool preintegration = false;       // pre-integrated transfer function over each segment's value ramp
  Filter filter = Filter::linear;
  Lighting lighting;
  // Adaptive sampling on the nested lattice (docs/optics.md, "Adaptive sampling"): each global macro
  // cell samples every 2^L-th point of the step's lattice, L = 0 .. max_level (0: off, at most 3),
  // chosen by partition/sample_levels.hpp. Not combinable with pre-integration (yet).
  int max_level = 0;
  // The level rule's threshold theta: a cell takes spacing h = step 2^L only while h^2 times the bound
  // on how fast sigma and colour * sigma change along a ray there (per world unit squared) stays below
  // it (and step 2^L sigma_max <= 1), i.e. a loose bound on the optical depth one segment can be off
  // by from treating its integrand as constant. Smaller is finer; at 0.01 ml256 keeps the fixed
  // lattice's RMSE (it barely coarsens), while constant regions still coarsen (docs/optics.md).
  double level_tolerance = 0.01;
  // render.tolerance: > 0 asks for the cheapest step, termination and pre-integration whose image is
  // within this RMSE of the converged reference (render/tolerance.hpp chooses them); 0: as given.
  double tolerance = 0.0;
  // render.crop and render.clip (core/clipping.hpp): the part of the volume that is drawn. Off (the
  // default), the ray caster's pipeline has no clipping code at all.
  Clipping clip;
};

struct Scene {
  VolumeSource volume;
  glm::dvec3 spacing{1.0};
  bool spacing_from_scene = false;  // "spacing" was given: it overrides a file header's (with a warning)
  TransferFunction transfer_function{{{0.0, glm::dvec3(0.0), 0.0}, {1.0, glm::dvec3(1.0), 1.0}}};
  Camera camera;
  int width = 512;
  int height = 512;
  RenderSettings render;
  StereoSettings stereo;
};

}  // namespace strata
